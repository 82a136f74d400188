# CPFA strategy: the 7 parameters of docs/model.md, "CPFA" (omega in radians).
name: CPFA_evolved_powerlaw
algorithm: cpfa
evolved_for: powerlaw
probability_of_switching_to_search: 0.8629537440894058  # p_s
probability_of_returning_to_nest: 3.575952313920796e-05  # p_r
uninformed_search_variation: 0.03910184915517027  # omega
rate_of_informed_search_decay: 0.22017853434206472  # lambda_id
rate_of_site_fidelity: 4.332320452368724  # lambda_sf
rate_of_laying_pheromone: 4.643711983067841  # lambda_lp
rate_of_pheromone_decay: 0.6805821459444091  # lambda_pd
provenance_distribution: powerlaw
provenance_scenario: "default scenario"
provenance_seed: "1"
provenance_generation: "31"
provenance_fitness: "388.40625"
provenance_source: "forage evolve --out /work/scratch/study-paper/evolve/powerlaw (optimizer ga, 31 generations of population 100 completed, fitness = mean resources delivered over 8 trials of its generation; chosen by the best score of any generation)"
