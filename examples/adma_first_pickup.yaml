# ADMA with both thresholds at 0 (docs/model.md, section 6): every robot
# starts on CPFA_u; at a pickup with at least one other resource near it
# (n > 0) it takes CPFA_c, at a pickup with none CPFA_u; at the nest, with any
# active pheromone, a robot on CPFA_u takes CPFA_c. With P = s^2 / (s^2 + 0)
# the response is 1 for every stimulus above 0 and 0 at 0: no draw decides.
# Why it beats CPFA_c on clustered: docs/reproduction.md, "Why the
# first-pickup ADMA beats CPFA_c on clustered" (examples/adma_first_minutes.py).
name: ADMA_first_pickup
algorithm: adma
uniform_strategy: ../params/CPFA_u.yaml    # the published CPFA_u, relative to this file
clustered_strategy: ../params/CPFA_c.yaml  # the published CPFA_c
pickup_threshold: 0  # theta_1
nest_threshold: 0    # theta_2
