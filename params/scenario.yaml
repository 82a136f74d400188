# The reference scenario (docs/model.md, "Scenario"). Units: metres, seconds,
# radians. Every key can be overridden on the command line: --set robots=48.
# This file and the built-in default scenario are the same (a test checks it).

# Time
ticks_per_second: 16
duration: 3600               # simulated seconds

# World
resources: 1280
clusters: 4                  # clusters of the clustered distribution
robots: 24
arena_size: 30               # square arena centred on the nest, no walls (as CPFA-ARGoS's experiments)
nest_radius: 0.25
resource_radius: 0.05
resource_spacing: 0.1        # no two resources closer than this
nest_clearance: 0.3          # no resource this close to the nest centre
resource_wall_margin: 0.185  # resources stay this far inside the arena's edge
pile_grid: 0.15              # grid of clusters and power-law piles
jumble_period: 1200          # jumble re-places the uncollected resources every 20 minutes

# Robots (foot-bot), start grid 6 across x 4 deep, 0.3 m apart, facing +x,
# and the CPFA controllers' motion settings (CPFA-ARGoS's experiment XML)
start_columns: 6
start_rows: 4
start_spacing: 0.3
robot_radius: 0.085
gripper_radius: 0            # ARGoS's 0.01: a gripper disc on the front of the rim that the rays see
drive_ramp: 0                # ARGoS's 1: a drive ramps as the wheels' 15 N allow; 0: a tenth of a tick late
contact_sub_steps: 1         # ARGoS's 10: the crowd's contacts solved and its bodies moved this many times a tick
contact_friction: 0.7        # ARGoS's 0.49: between two bodies in contact
chipmunk_contacts: 0         # ARGoS's 1: a pair pushes once overlapping, impulses carried from step to step
wheel_base: 0.14             # m between the wheels
forward_speed: 0.16          # m/s
rotation_speed: 0.08         # m/s wheel speed turning in place (1.143 rad/s)
search_step: 0.08
obstacle_range: 0.1          # the proximity ring's rays reach this far beyond the body
arrival_tolerance: 0.05      # a target is reached closer than this
heading_tolerance: 0.1       # rad: drive straight when the heading is off by less
pickup_range: 0.13           # centre-to-resource distance for a pickup
survey_radius: 0.283         # resources counted around a pickup (n)
decision_period: 0.5         # seconds between searching decisions, p_s draws and pheromone updates
