# forage 0.1.0 commit 2bca7066d274641e72f70fcc71f0f5ba39dedd03
# command: forage reproduce --out STUDY --scale paper --threads 2
# scenario (forage reproduce --scale paper): ticks_per_second=16 resources=1280 clusters=4 robots=24 start_columns=6 start_rows=4 duration=3600 arena_size=30 nest_radius=0.25 resource_radius=0.05 resource_spacing=0.1 nest_clearance=0.3 resource_wall_margin=0.185 pile_grid=0.15 jumble_period=1200 start_spacing=0.3 robot_radius=0.085 wheel_base=0.14 forward_speed=0.16 rotation_speed=0.08 search_step=0.08 obstacle_range=0.1 arrival_tolerance=0.05 heading_tolerance=0.1 pickup_range=0.13 survey_radius=0.283 decision_period=0.5
# seeds: GA seed 1: its xoshiro256** stream draws every generation's trial seeds s; run r of distribution D (index in uniform..mystery) in the block of s uses derive_seed(derive_seed(s, D), r) for ADMA and every specialist; re-scoring and validation use the block of derive_seed(1, 0x43414c4942524154)
# strategy ADMA (adma): STUDY/library/ADMA.yaml xxh64:e33078611f605f7a STUDY/library/CPFA_u.yaml xxh64:b7dc0431a60f9378 STUDY/library/CPFA_c.yaml xxh64:fda5dec03d94e952
# strategy CPFA_u (cpfa): STUDY/library/CPFA_u.yaml xxh64:b7dc0431a60f9378
# strategy CPFA_c (cpfa): STUDY/library/CPFA_c.yaml xxh64:fda5dec03d94e952
# strategy CPFA_p (cpfa): STUDY/library/CPFA_p.yaml xxh64:528efc097fa70ffb
# strategy CPFA_j (cpfa): STUDY/library/CPFA_j.yaml xxh64:a486746fc17ed2e9
# strategy CPFA_m (cpfa): STUDY/library/CPFA_m.yaml xxh64:7e845f2de7ca9576
# calibrated by forage calibrate from STUDY/library/ADMA.yaml (best of generation 5): objective (worst ratio to the best specialist over uniform, clustered, powerlaw) 0.8581 on 100 fresh runs per distribution, against 0.8499 for the starting thresholds
# ADMA: every robot starts on the uniform strategy and re-decides by response thresholds.
name: ADMA_calibrated
algorithm: adma
uniform_strategy: "CPFA_u.yaml"  # relative to this file
clustered_strategy: "CPFA_c.yaml"
pickup_threshold: 1.0500715298159264  # theta_1
nest_threshold: 0.8787105804804206  # theta_2
