#pragma once
// The scenario: every setting of the simulated world and its robots.
//
// Defaults are the reference setting (docs/model.md); `params/scenario.yaml` ships the same
// values (a test checks they agree) and every item can be overridden with
// `--set key=value`. Units: metres, seconds, radians.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/yaml_reader.hpp"
#include "sim/resource_layout.hpp"

namespace forage::sim {

enum class Distribution { uniform, clustered, powerlaw, jumble, mystery };

// Throws InputError naming `where` (an option or file) for an unknown name.
Distribution parse_distribution(const std::string& name, const std::string& where = "--distribution");
const char* distribution_name(Distribution distribution);
const std::vector<std::string>& distribution_names();

// The scenario's numbers: plain data, so the MPI wire sends them as their bytes.
struct ScenarioNumbers {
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
  double resource_wall_margin = 0.185;  // resources stay this far inside the arena's edge (CPFA-ARGoS: robot radius + 2 resource radii)
  double pile_grid = 0.15;              // spacing of resources in clusters and power-law piles
  double jumble_period = 1200.0;        // seconds between jumble re-placements

  // Robots (foot-bot) and their controllers' motion settings (CPFA-ARGoS's XML).
  int start_columns = 6;
  int start_rows = 4;
  double start_spacing = 0.30;
  double robot_radius = 0.085;
  // Two details of ARGoS's foot-bot that are off by default until the crowd
  // holds with them (docs/fidelity.md, "The foot-bot's gripper, drive ramp and
  // radius"). dynamics2d's foot-bot carries its gripper as a disc of 0.01 m
  // centred on the front of its rim; no body collides with it, but the
  // proximity rays see it (0: no gripper). drive_ramp 1: a drive ramps up and
  // down as the wheels' 15 N on body and gripper allow; 0: it is taken up a
  // tenth of a tick late, as a turn is.
  double gripper_radius = 0.0;
  int drive_ramp = 0;
  // Contacts solved this many times a tick, each from where the last left the bodies (dynamics2d: 10).
  int contact_sub_steps = 1;
  // Friction between two bodies in contact. dynamics2d gives the foot-bot's shape 0.7, and chipmunk
  // takes the product of the two shapes' (0.49).
  double contact_friction = 0.7;
  // 1: contacts as chipmunk keeps them (ContactSettings::chipmunk), and overlaps not moved apart.
  int chipmunk_contacts = 0;
  double wheel_base = 0.14;         // m between the wheels
  double forward_speed = 0.16;      // m/s, wheel speed driving straight
  double rotation_speed = 0.08;     // m/s, wheel speed (opposite signs) turning in place
  double search_step = 0.08;        // m
  double obstacle_range = 0.10;     // proximity rays reach this far beyond the body
  double arrival_tolerance = 0.05;  // m: a target is reached closer than this
  double heading_tolerance = 0.10;  // rad: a robot drives straight when its heading is off by less
  double pickup_range = 0.13;       // centre-to-resource distance for a pickup
  double survey_radius = 0.283;     // resources counted around a pickup
  double decision_period = 0.5;     // s between searching decisions, p_s draws and pheromone updates

  double half_size() const { return arena_size / 2.0; }
  std::int64_t total_ticks() const;
};

struct Scenario : ScenarioNumbers {
  // The starting resources read from a file (the setting resources_file),
  // which replace the distribution's placement; null: placed by the
  // distribution. Never changed once read, so the copies of a scenario (one
  // a trial) share it.
  std::shared_ptr<const ResourceLayout> resource_layout;
};

// Driving straight with the heading off by more than 60 degrees ends farther
// from the target than it started (2 sin(a / 2) > 1), so a robot would never
// arrive: heading tolerances stay below that.
inline constexpr double kMaxHeadingTolerance = 1.0;  // rad

// Throws InputError naming `source` when robots moving at the scenario's
// speeds on a clock of `ticks_per_second` could never come to rest within
// `arrival_tolerance` of a target (a drive overshoots by one to two steps of
// forward_speed / ticks_per_second) or face most bearings within
// `heading_tolerance` (they turn in steps of 2 x rotation_speed / wheel_base /
// ticks_per_second). load_scenario checks the scenario's own tolerances;
// DDSA brings its own clock and tolerances (sim::check_motion in world.hpp).
void check_motion(const Scenario& scenario, int ticks_per_second, double arrival_tolerance, double heading_tolerance,
                  const std::string& source);

// The scenario in `path` with `overrides` applied; unknown keys and bad values
// are InputErrors naming the file and line. An empty path is the default.
// A relative resources_file is found from the scenario file's directory when
// the file gives it, from the working directory when a --set does.
Scenario load_scenario(const std::string& path, Overrides* overrides);
// The default scenario with `overrides` applied (nullptr: none).
Scenario default_scenario(Overrides* overrides = nullptr);
// The setting names, for --set error messages.
const std::vector<std::string>& scenario_keys();
// The settings among scenario_keys() that are whole numbers.
const std::vector<std::string>& scenario_whole_number_keys();
// The settings among scenario_keys() that are text (resources_file and its
// hash); the rest are reals.
const std::vector<std::string>& scenario_text_keys();
// The scenario as YAML text, in the format load_scenario reads. With a
// resources_file, its last two lines name the file (absolute) and the hash of
// its contents, which load_scenario checks when it reads them back: a
// scenario written before the file changed is refused.
std::string scenario_to_yaml(const Scenario& scenario);

}  // namespace forage::sim
