# The published optimised CPFA set evolved for the clustered distribution (docs/model.md section 9).
name: CPFA_c
algorithm: cpfa
evolved_for: clustered
probability_of_switching_to_search: 1  # p_s
probability_of_returning_to_nest: 0  # p_r
uninformed_search_variation: 0.2401  # omega, radians
rate_of_informed_search_decay: 0.2062  # lambda_id, per search step
rate_of_site_fidelity: 3.9013  # lambda_sf
rate_of_laying_pheromone: 1.1025  # lambda_lp
rate_of_pheromone_decay: 0.2460  # lambda_pd, per second
