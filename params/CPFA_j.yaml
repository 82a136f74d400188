# The published optimised CPFA set evolved for the jumble distribution (docs/model.md section 9).
name: CPFA_j
algorithm: cpfa
evolved_for: jumble
probability_of_switching_to_search: 1  # p_s
probability_of_returning_to_nest: 0  # p_r
uninformed_search_variation: 0.02032  # omega, radians
rate_of_informed_search_decay: 0.1694  # lambda_id, per search step
rate_of_site_fidelity: 17.8361  # lambda_sf
rate_of_laying_pheromone: 16.5574  # lambda_lp
rate_of_pheromone_decay: 0.4946  # lambda_pd, per second
