# The reference scenario (SPEC sections 1 and 2). Units: metres, seconds,
# radians. Every key can be overridden on the command line: --set robots=48.
# This file and the built-in default scenario are the same (a test checks it).

# Time
ticks_per_second: 16
duration: 3600               # simulated seconds

# World
resources: 1280
clusters: 4                  # clusters of the clustered distribution
robots: 24
arena_size: 30               # square arena centred on the nest, walls at +-15 m
nest_radius: 0.25
resource_radius: 0.05
resource_spacing: 0.1        # no two resources closer than this
nest_clearance: 0.3          # no resource this close to the nest centre
resource_wall_margin: 0.1    # modelling choice: resources stay this far inside the walls, within a robot's reach
pile_grid: 0.15              # grid of clusters and power-law piles
jumble_period: 1200          # jumble re-places the uncollected resources every 20 minutes

# Robots (foot-bot), start grid 6 across x 4 deep, 0.3 m apart, facing +x
start_columns: 6
start_rows: 4
start_spacing: 0.3
robot_radius: 0.085
forward_speed: 0.16          # m/s
turn_rate: 1.143             # rad/s in place (wheels at +-8 cm/s, 0.14 m apart)
search_step: 0.08
obstacle_range: 0.1          # robots and walls sensed this far from the body
avoidance_step: 0.08         # driven once the way is free, before heading for the goal again
stuck_time: 3                # modelling choice: blocked this long, a robot backs away and waits (no gridlock)
retreat_distance: 0.3
pickup_range: 0.13           # centre-to-resource distance for a pickup
survey_radius: 0.283         # resources counted around a pickup (n)
departure_check: 0.5         # seconds between p_s draws while travelling uninformed
searcher_gap: 0.16           # DDSA: distance between neighbouring spiral passes
