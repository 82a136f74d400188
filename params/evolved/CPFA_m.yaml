# CPFA strategy: the 7 parameters of docs/model.md, "CPFA" (omega in radians).
name: CPFA_m
algorithm: cpfa
evolved_for: mystery
probability_of_switching_to_search: 0.7032399637844421  # p_s
probability_of_returning_to_nest: 4.351467015949874e-05  # p_r
uninformed_search_variation: 0.04052073249851496  # omega
rate_of_informed_search_decay: 0.17134285650852227  # lambda_id
rate_of_site_fidelity: 3.6987319518752324  # lambda_sf
rate_of_laying_pheromone: 6.904011903650405  # lambda_lp
rate_of_pheromone_decay: 0.9263925075650297  # lambda_pd
provenance_distribution: mystery
provenance_scenario: "default scenario"
provenance_seed: "1"
provenance_generation: "92"
provenance_fitness: "398.75"
provenance_source: "forage export STUDY/evolve/mystery (optimizer ga, 100 generations of population 100 completed, fitness = mean resources delivered over 8 trials of its generation; chosen by the best re-scored mean of 63 candidates (best of generation 92)); evolved on the model before the crowd model, re-scored on the crowd model at eb15140 on the same seeds (it was 387.575 on the model it was evolved on); re-scored again with one contact a pair of touching bodies at 10ba0e1 on the same seeds (it was 391.075 on the crowd model)"
provenance_rescored_mean: "388.425"  # resources delivered on fresh seeds
provenance_rescored_ci95_low: "352.199375"
provenance_rescored_ci95_high: "422.076875"
provenance_rescored_trials: "40"
provenance_rescored_seed: "17079737626245797153"  # trial t: derive_seed(this, t)
