# CPFA strategy: the 7 parameters of docs/model.md, "CPFA" (omega in radians).
name: CPFA_u
algorithm: cpfa
evolved_for: uniform
probability_of_switching_to_search: 0.6893135670054116  # p_s
probability_of_returning_to_nest: 1.8612291529659633e-05  # p_r
uninformed_search_variation: 0.030327643411685472  # omega
rate_of_informed_search_decay: 7.506138056588792  # lambda_id
rate_of_site_fidelity: 12.89662869122065  # lambda_sf
rate_of_laying_pheromone: 17.82998543034013  # lambda_lp
rate_of_pheromone_decay: 6.776292861094047  # lambda_pd
provenance_distribution: uniform
provenance_scenario: "default scenario"
provenance_seed: "1"
provenance_generation: "63"
provenance_fitness: "492.1875"
provenance_source: "forage export STUDY/evolve/uniform (optimizer ga, 100 generations of population 100 completed, fitness = mean resources delivered over 8 trials of its generation; chosen by the best re-scored mean of 87 candidates (best of generation 63)); evolved on the model before the crowd model, re-scored on the crowd model at eb15140 on the same seeds (it was 493.325 on the model it was evolved on); re-scored again with one contact a pair of touching bodies at 10ba0e1 on the same seeds (it was 503.025 on the crowd model)"
provenance_rescored_mean: "503.425"  # resources delivered on fresh seeds
provenance_rescored_ci95_low: "500.39937499999996"
provenance_rescored_ci95_high: "506.375"
provenance_rescored_trials: "40"
provenance_rescored_seed: "17079737626245797153"  # trial t: derive_seed(this, t)
