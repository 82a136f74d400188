# forage reproduce: ADMA over this library's CPFA_u and CPFA_c with the paper's thresholds
# ADMA: every robot starts on the uniform strategy and re-decides by response thresholds.
name: ADMA
algorithm: adma
uniform_strategy: "CPFA_u.yaml"  # relative to this file
clustered_strategy: "CPFA_c.yaml"
pickup_threshold: 1  # theta_1
nest_threshold: 1  # theta_2
