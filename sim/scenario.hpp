#pragma once
// The scenario: every setting of the simulated world (SPEC section 1 and 2).
//
// Defaults are the reference setting; `params/scenario.yaml` ships the same
// values (a test checks they agree) and every item can be overridden with
// `--set key=value`. Units: metres, seconds, radians.
#include <cstdint>
#include <string>
#include <vector>

#include "core/yaml_reader.hpp"

namespace forage::sim {

enum class Distribution { uniform, clustered, powerlaw, jumble, mystery };

// Throws InputError naming `where` (an option or file) for an unknown name.
Distribution parse_distribution(const std::string& name, const std::string& where = "--distribution");
const char* distribution_name(Distribution distribution);
const std::vector<std::string>& distribution_names();

struct Scenario {
  // Time.
  int ticks_per_second = 16;
  double duration = 3600.0;  // simulated seconds

  // World.
  int resources = 1280;
  int clusters = 4;
  int robots = 24;
  double arena_size = 30.0;  // side of the square arena centred on the nest, metres
  double nest_radius = 0.25;
  double resource_radius = 0.05;
  double resource_spacing = 0.10;       // minimum distance between two resources
  double nest_clearance = 0.30;         // no resource this close to the nest centre
  double resource_wall_margin = 0.10;   // modelling choice: resources stay this far inside the walls, so a robot can reach them
  double pile_grid = 0.15;              // spacing of resources in clusters and power-law piles
  double jumble_period = 1200.0;        // seconds between jumble re-placements

  // Robots (foot-bot).
  int start_columns = 6;
  int start_rows = 4;
  double start_spacing = 0.30;
  double robot_radius = 0.085;
  double forward_speed = 0.16;    // m/s
  double turn_rate = 1.143;       // rad/s, turning in place
  double search_step = 0.08;      // m
  double obstacle_range = 0.10;   // robots and walls are sensed this far from the body
  double avoidance_step = 0.08;   // m driven forward once the way is clear, before heading for the goal again
  double stuck_time = 3.0;        // s blocked before a robot backs away from its nearest neighbour
  double retreat_distance = 0.3;  // m backed away (then a random wait of up to stuck_time)
  double pickup_range = 0.13;     // centre-to-resource distance for a pickup
  double survey_radius = 0.283;   // resources counted around a pickup
  double departure_check = 0.5;   // s between p_s draws while travelling uninformed
  double searcher_gap = 0.16;     // DDSA: distance between neighbouring spiral passes

  double half_size() const { return arena_size / 2.0; }
  std::int64_t total_ticks() const;
};

// The scenario in `path` with `overrides` applied; unknown keys and bad values
// are InputErrors naming the file and line. An empty path is the default.
Scenario load_scenario(const std::string& path, Overrides* overrides);
// The default scenario with `overrides` applied (nullptr: none).
Scenario default_scenario(Overrides* overrides = nullptr);
// The setting names, for --set error messages.
const std::vector<std::string>& scenario_keys();
// The settings among scenario_keys() that are whole numbers (the rest are reals).
const std::vector<std::string>& scenario_whole_number_keys();
// The scenario as YAML text, in the format load_scenario reads.
std::string scenario_to_yaml(const Scenario& scenario);

}  // namespace forage::sim
