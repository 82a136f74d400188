# The published optimised CPFA set evolved for the mystery distribution (docs/model.md section 9).
name: CPFA_m
algorithm: cpfa
evolved_for: mystery
probability_of_switching_to_search: 0.1539  # p_s
probability_of_returning_to_nest: 0  # p_r
uninformed_search_variation: 0  # omega, radians
rate_of_informed_search_decay: 2.5484  # lambda_id, per search step
rate_of_site_fidelity: 13.068  # lambda_sf
rate_of_laying_pheromone: 6.8329  # lambda_lp
rate_of_pheromone_decay: 1.1251  # lambda_pd, per second
