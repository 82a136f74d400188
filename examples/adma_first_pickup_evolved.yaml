# examples/adma_first_pickup.yaml on the evolved library (params/evolved/):
# ADMA with both thresholds at 0 (docs/model.md, section 6). Every robot
# starts on CPFA_u and takes CPFA_c at its first pickup with another resource
# near it. On clustered it does not beat this library's CPFA_c:
# docs/reproduction.md, "Why the first-pickup ADMA beats CPFA_c on clustered".
name: ADMA_first_pickup_evolved
algorithm: adma
uniform_strategy: ../params/evolved/CPFA_u.yaml    # the evolved CPFA_u, relative to this file
clustered_strategy: ../params/evolved/CPFA_c.yaml  # the evolved CPFA_c
pickup_threshold: 0  # theta_1
nest_threshold: 0    # theta_2
