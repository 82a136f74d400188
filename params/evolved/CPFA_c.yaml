# CPFA strategy: the 7 parameters of docs/model.md, "CPFA" (omega in radians).
name: CPFA_c
algorithm: cpfa
evolved_for: clustered
probability_of_switching_to_search: 0.988059026604345  # p_s
probability_of_returning_to_nest: 0.0005954375108829461  # p_r
uninformed_search_variation: 0.09672928141355489  # omega
rate_of_informed_search_decay: 0.07666861799776468  # lambda_id
rate_of_site_fidelity: 0.16104060254485741  # lambda_sf
rate_of_laying_pheromone: 3.8385811873615583  # lambda_lp
rate_of_pheromone_decay: 0.09951565818584392  # lambda_pd
provenance_distribution: clustered
provenance_scenario: "default scenario"
provenance_seed: "1"
provenance_generation: "21"
provenance_fitness: "349.25"
provenance_source: "forage export STUDY/evolve/clustered (optimizer ga, 100 generations of population 100 completed, fitness = mean resources delivered over 8 trials of its generation; chosen by the best re-scored mean of 72 candidates (best of generation 21)); evolved on the model before the crowd model, re-scored on the crowd model at eb15140 on the same seeds (it was 343.55 on the model it was evolved on); re-scored again with one contact a pair of touching bodies at 10ba0e1 on the same seeds (it was 349 on the crowd model)"
provenance_rescored_mean: "350.8"  # resources delivered on fresh seeds
provenance_rescored_ci95_low: "335.375"
provenance_rescored_ci95_high: "366.35062500000004"
provenance_rescored_trials: "40"
provenance_rescored_seed: "17079737626245797153"  # trial t: derive_seed(this, t)
