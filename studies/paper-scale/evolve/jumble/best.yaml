# CPFA strategy: the 7 parameters of docs/model.md, "CPFA" (omega in radians).
name: CPFA_evolved_jumble
algorithm: cpfa
evolved_for: jumble
probability_of_switching_to_search: 0.6956331232077466  # p_s
probability_of_returning_to_nest: 0.00012380298836714256  # p_r
uninformed_search_variation: 0.03148638249839257  # omega
rate_of_informed_search_decay: 0.22966668106624866  # lambda_id
rate_of_site_fidelity: 5.047520853716151  # lambda_sf
rate_of_laying_pheromone: 17.402875785256533  # lambda_lp
rate_of_pheromone_decay: 3.7883988420760017  # lambda_pd
provenance_distribution: jumble
provenance_scenario: "default scenario"
provenance_seed: "1"
provenance_generation: "65"
provenance_fitness: "392.5"
provenance_source: "forage evolve --out /work/scratch/study-paper/evolve/jumble (optimizer ga, 65 generations of population 100 completed, fitness = mean resources delivered over 8 trials of its generation; chosen by the best score of any generation)"
