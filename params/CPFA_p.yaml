# The published optimised CPFA set evolved for the powerlaw distribution (docs/model.md section 9).
name: CPFA_p
algorithm: cpfa
evolved_for: powerlaw
probability_of_switching_to_search: 1  # p_s
probability_of_returning_to_nest: 0  # p_r
uninformed_search_variation: 0.0453  # omega, radians
rate_of_informed_search_decay: 1.1314  # lambda_id, per search step
rate_of_site_fidelity: 4.3540  # lambda_sf
rate_of_laying_pheromone: 18.165  # lambda_lp
rate_of_pheromone_decay: 1.9824  # lambda_pd, per second
