# CPFA strategy: the 7 parameters of docs/model.md, "CPFA" (omega in radians).
name: CPFA_p
algorithm: cpfa
evolved_for: powerlaw
probability_of_switching_to_search: 0.9283265076198364  # p_s
probability_of_returning_to_nest: 2.0809084704963272e-05  # p_r
uninformed_search_variation: 0.034835747665735044  # omega
rate_of_informed_search_decay: 0.31662380935427115  # lambda_id
rate_of_site_fidelity: 2.9171735861176495  # lambda_sf
rate_of_laying_pheromone: 7.570976311874876  # lambda_lp
rate_of_pheromone_decay: 0.6177217272814555  # lambda_pd
provenance_distribution: powerlaw
provenance_scenario: "default scenario"
provenance_seed: "1"
provenance_generation: "97"
provenance_fitness: "415.375"
provenance_source: "forage export STUDY/evolve/powerlaw (optimizer ga, 100 generations of population 100 completed, fitness = mean resources delivered over 8 trials of its generation; chosen by the best re-scored mean of 78 candidates (best of generation 97)); evolved on the model before the crowd model, re-scored on the crowd model at eb15140 on the same seeds (it was 402.35 on the model it was evolved on); re-scored again with one contact a pair of touching bodies at 10ba0e1 on the same seeds (it was 408.75 on the crowd model)"
provenance_rescored_mean: "405.675"  # resources delivered on fresh seeds
provenance_rescored_ci95_low: "394.824375"
provenance_rescored_ci95_high: "417.15"
provenance_rescored_trials: "40"
provenance_rescored_seed: "17079737626245797153"  # trial t: derive_seed(this, t)
