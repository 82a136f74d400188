# CPFA strategy: the 7 parameters of docs/model.md, "CPFA" (omega in radians).
name: CPFA_j
algorithm: cpfa
evolved_for: jumble
probability_of_switching_to_search: 0.7947073775564727  # p_s
probability_of_returning_to_nest: 5.5115908430867365e-05  # p_r
uninformed_search_variation: 0.002074680377131807  # omega
rate_of_informed_search_decay: 0.14214160996259304  # lambda_id
rate_of_site_fidelity: 6.0033518863336734  # lambda_sf
rate_of_laying_pheromone: 6.858709838490329  # lambda_lp
rate_of_pheromone_decay: 3.168411893936546  # lambda_pd
provenance_distribution: jumble
provenance_scenario: "default scenario"
provenance_seed: "1"
provenance_generation: "51"
provenance_fitness: "442.25"
provenance_source: "forage export STUDY/evolve/jumble (optimizer ga, 100 generations of population 100 completed, fitness = mean resources delivered over 8 trials of its generation; chosen by the best re-scored mean of 83 candidates (best of generation 51)); evolved on the model before the crowd model, re-scored on the crowd model at eb15140 on the same seeds (it was 420.25 on the model it was evolved on); re-scored again with one contact a pair of touching bodies at 10ba0e1 on the same seeds (it was 403.825 on the crowd model)"
provenance_rescored_mean: "413.425"  # resources delivered on fresh seeds
provenance_rescored_ci95_low: "377.175"
provenance_rescored_ci95_high: "450.05249999999995"
provenance_rescored_trials: "40"
provenance_rescored_seed: "17079737626245797153"  # trial t: derive_seed(this, t)
