# forage 0.1.0 commit 2bca7066d274641e72f70fcc71f0f5ba39dedd03
# command: forage reproduce --out STUDY --scale paper --threads 2
# scenario (forage reproduce --scale paper): ticks_per_second=16 resources=1280 clusters=4 robots=24 start_columns=6 start_rows=4 duration=3600 arena_size=30 nest_radius=0.25 resource_radius=0.05 resource_spacing=0.1 nest_clearance=0.3 resource_wall_margin=0.185 pile_grid=0.15 jumble_period=1200 start_spacing=0.3 robot_radius=0.085 wheel_base=0.14 forward_speed=0.16 rotation_speed=0.08 search_step=0.08 obstacle_range=0.1 arrival_tolerance=0.05 heading_tolerance=0.1 pickup_range=0.13 survey_radius=0.283 decision_period=0.5
# seeds: GA seed 1: its xoshiro256** stream draws every generation's trial seeds s; run r of distribution D (index in uniform..mystery) in the block of s uses derive_seed(derive_seed(s, D), r) for ADMA and every specialist; re-scoring and validation use the block of derive_seed(1, 0x43414c4942524154)
# strategy ADMA (adma): params/adma.yaml xxh64:f825846b90290041 params/CPFA_u.yaml xxh64:83f7050553099a32 params/CPFA_c.yaml xxh64:76add634aa6ec579
# strategy CPFA_u (cpfa): params/CPFA_u.yaml xxh64:83f7050553099a32
# strategy CPFA_c (cpfa): params/CPFA_c.yaml xxh64:76add634aa6ec579
# strategy CPFA_p (cpfa): params/CPFA_p.yaml xxh64:e1807fba0d8d609e
# strategy CPFA_j (cpfa): params/CPFA_j.yaml xxh64:e48bf9f506869309
# strategy CPFA_m (cpfa): params/CPFA_m.yaml xxh64:9c6d3679e8a412e7
# calibrated by forage calibrate from params/adma.yaml (best of generation 4): objective (worst ratio to the best specialist over uniform, clustered, powerlaw) 0.9334 on 100 fresh runs per distribution, against 0.7951 for the starting thresholds
# ADMA: every robot starts on the uniform strategy and re-decides by response thresholds.
name: ADMA_calibrated
algorithm: adma
uniform_strategy: "CPFA_u.yaml"  # relative to this file
clustered_strategy: "CPFA_c.yaml"
pickup_threshold: 3.9639145931666975  # theta_1
nest_threshold: 0.0022887960619459506  # theta_2
