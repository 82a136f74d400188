# forage 0.1.0 commit 2bca7066d274641e72f70fcc71f0f5ba39dedd03
# command: forage reproduce --out /work/scratch/study-paper --scale paper --threads 2
# scenario (default scenario): ticks_per_second=16 resources=1280 clusters=4 robots=24 start_columns=6 start_rows=4 duration=3600 arena_size=30 nest_radius=0.25 resource_radius=0.05 resource_spacing=0.1 nest_clearance=0.3 resource_wall_margin=0.185 pile_grid=0.15 jumble_period=1200 start_spacing=0.3 robot_radius=0.085 wheel_base=0.14 forward_speed=0.16 rotation_speed=0.08 search_step=0.08 obstacle_range=0.1 arrival_tolerance=0.05 heading_tolerance=0.1 pickup_range=0.13 survey_radius=0.283 decision_period=0.5
# seeds: GA seed 1: the GA's xoshiro256** stream draws every generation's trial seeds; re-scoring trial t uses derive_seed(derive_seed(1, 0x524553434f524553), t)
# forage evolve: the resolved configuration of this run (GA settings, distribution, optimizer,
# scenario). `forage resume` compares it with checkpoint.bin and refuses a changed key unless
# --force; to run more generations use `forage resume DIR --generations G` instead of editing.
population: 100
generations: 100
trials: 8
tournament: 2
crossover: uniform
crossover_rate: 1
mutation_rate: 0.3
mutation_sigma: 0.1
elites: 4
blx_alpha: 0.5
sbx_eta: 15
target_fitness: none
stall_generations: 0
wall_time_limit: 0
seed: 1
encoding: scaled
mutation: self_adaptive
elite_scores: accumulate
immigrants: 0.1
distribution: mystery
optimizer: ga
rescore_trials: 40
rescore_finalists: 5
ticks_per_second: 16
resources: 1280
clusters: 4
robots: 24
start_columns: 6
start_rows: 4
duration: 3600
arena_size: 30
nest_radius: 0.25
resource_radius: 0.05
resource_spacing: 0.1
nest_clearance: 0.3
resource_wall_margin: 0.185
pile_grid: 0.15
jumble_period: 1200
start_spacing: 0.3
robot_radius: 0.085
wheel_base: 0.14
forward_speed: 0.16
rotation_speed: 0.08
search_step: 0.08
obstacle_range: 0.1
arrival_tolerance: 0.05
heading_tolerance: 0.1
pickup_range: 0.13
survey_radius: 0.283
decision_period: 0.5
