# CPFA strategy: the 7 parameters of docs/model.md, "CPFA" (omega in radians).
name: CPFA_evolved_mystery
algorithm: cpfa
evolved_for: mystery
probability_of_switching_to_search: 0.24742186795307208  # p_s
probability_of_returning_to_nest: 4.602674862262085e-05  # p_r
uninformed_search_variation: 0.03166090568399165  # omega
rate_of_informed_search_decay: 0.27949946877928034  # lambda_id
rate_of_site_fidelity: 2.6034189872207625  # lambda_sf
rate_of_laying_pheromone: 6.858709838490329  # lambda_lp
rate_of_pheromone_decay: 0.601899453381303  # lambda_pd
provenance_distribution: mystery
provenance_scenario: "default scenario"
provenance_seed: "1"
provenance_generation: "54"
provenance_fitness: "369.875"
provenance_source: "forage evolve --out /work/scratch/study-paper/evolve/mystery (optimizer ga, 60 generations of population 100 completed, fitness = mean resources delivered over 8 trials of its generation; chosen by the best score of any generation)"
