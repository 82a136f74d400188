# CPFA strategy: the 7 parameters of docs/model.md, "CPFA" (omega in radians).
name: CPFA_evolved_clustered
algorithm: cpfa
evolved_for: clustered
probability_of_switching_to_search: 0.393339133745895  # p_s
probability_of_returning_to_nest: 0.0037189122187102036  # p_r
uninformed_search_variation: 0.046904547455033634  # omega
rate_of_informed_search_decay: 0.07877600704668136  # lambda_id
rate_of_site_fidelity: 2.3437943819215734  # lambda_sf
rate_of_laying_pheromone: 4.095279426519962  # lambda_lp
rate_of_pheromone_decay: 0.01658296923369164  # lambda_pd
provenance_distribution: clustered
provenance_scenario: "default scenario"
provenance_seed: "1"
provenance_generation: "1"
provenance_fitness: "286.5"
provenance_source: "forage evolve --out /work/scratch/study-paper/evolve/clustered (optimizer ga, 1 generations of population 100 completed, fitness = mean resources delivered over 8 trials of its generation; chosen by the best score of any generation)"
