# CPFA strategy: the 7 parameters of docs/model.md, "CPFA" (omega in radians).
name: CPFA_evolved_mystery
algorithm: cpfa
evolved_for: mystery
probability_of_switching_to_search: 0.1087724517135438  # p_s
probability_of_returning_to_nest: 9.324420101081122e-06  # p_r
uninformed_search_variation: 0.04145802969592608  # omega
rate_of_informed_search_decay: 0.2254329610315701  # lambda_id
rate_of_site_fidelity: 2.080173142059705  # lambda_sf
rate_of_laying_pheromone: 12.931024718507091  # lambda_lp
rate_of_pheromone_decay: 4.037287318532759  # lambda_pd
provenance_distribution: mystery
provenance_scenario: "default scenario"
provenance_seed: "1"
provenance_generation: "49"
provenance_fitness: "360.5"
provenance_source: "forage evolve --out /work/scratch/study-paper/evolve/mystery (optimizer ga, 49 generations of population 100 completed, fitness = mean resources delivered over 8 trials of its generation; chosen by the best score of any generation)"
