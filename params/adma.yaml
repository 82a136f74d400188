# ADMA (docs/model.md, "ADMA"): every robot starts on the uniform strategy and
# re-decides by response thresholds P = s^2 / (s^2 + theta^2).
name: ADMA
algorithm: adma
uniform_strategy: CPFA_u.yaml    # CPFA_u, relative to this file
clustered_strategy: CPFA_c.yaml  # CPFA_c
pickup_threshold: 1   # theta_1; stimulus n = other resources left near the pickup
nest_threshold: 1     # theta_2; stimulus m = active pheromone trails (a modelling choice: the ADMA paper gives no value)
