# CPFA strategy: the 7 parameters of docs/model.md, "CPFA" (omega in radians).
name: CPFA_evolved_clustered
algorithm: cpfa
evolved_for: clustered
probability_of_switching_to_search: 0.8115744505918185  # p_s
probability_of_returning_to_nest: 0.0002472934388267089  # p_r
uninformed_search_variation: 0.07617769422429616  # omega
rate_of_informed_search_decay: 0.10000747454821671  # lambda_id
rate_of_site_fidelity: 1.9810928507476877  # lambda_sf
rate_of_laying_pheromone: 5.03412593865816  # lambda_lp
rate_of_pheromone_decay: 0.03459698889887034  # lambda_pd
provenance_distribution: clustered
provenance_scenario: "default scenario"
provenance_seed: "1"
provenance_generation: "13"
provenance_fitness: "346.575"
provenance_source: "forage evolve --out /work/scratch/study-paper/evolve/clustered (optimizer ga, 14 generations of population 100 completed, fitness = mean resources delivered over 8 trials of its generation; chosen by the best score of any generation)"
