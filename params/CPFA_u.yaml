# The published optimised CPFA set evolved for the uniform distribution (docs/model.md section 9).
name: CPFA_u
algorithm: cpfa
evolved_for: uniform
probability_of_switching_to_search: 1  # p_s
probability_of_returning_to_nest: 0  # p_r
uninformed_search_variation: 0.0395  # omega, radians
rate_of_informed_search_decay: 0.06925  # lambda_id, per search step
rate_of_site_fidelity: 12.6571  # lambda_sf
rate_of_laying_pheromone: 16.3573  # lambda_lp
rate_of_pheromone_decay: 0.30182  # lambda_pd, per second
