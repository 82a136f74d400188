#include "sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <utility>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "core/input_error.hpp"
#include "sim/body_contacts.hpp"

namespace forage::sim {

static const std::vector<std::string> kDistributionNames = {"uniform", "clustered", "powerlaw", "jumble", "mystery"};

const std::vector<std::string>& distribution_names() { return kDistributionNames; }

Distribution parse_distribution(const std::string& name, const std::string& where) {
  for (std::size_t i = 0; i < kDistributionNames.size(); ++i)
    if (kDistributionNames[i] == name) return static_cast<Distribution>(i);
  const std::string suggestion = closest_match(name, kDistributionNames.data(), kDistributionNames.size());
  throw InputError(fmt::format("{}: unknown distribution '{}'{}; expected uniform, clustered, powerlaw, jumble or mystery",
                               where, name, suggestion.empty() ? "" : fmt::format(" (did you mean '{}'?)", suggestion)));
}

const char* distribution_name(Distribution distribution) {
  return kDistributionNames[static_cast<std::size_t>(distribution)].c_str();
}

std::int64_t ScenarioNumbers::total_ticks() const { return std::llround(duration * ticks_per_second); }

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr int kMostResources = 10000000;

// One table drives reading, writing and the key list, so they cannot drift.
struct RealField {
  const char* key;
  double Scenario::*member;
  double low;
  double high;
};
struct WholeField {
  const char* key;
  int Scenario::*member;
  int low;
  int high;
};

const WholeField kWholeFields[] = {
    {"ticks_per_second", &Scenario::ticks_per_second, 1, 1000},
    {"resources", &Scenario::resources, 1, kMostResources},
    {"clusters", &Scenario::clusters, 1, 100000},
    {"robots", &Scenario::robots, 1, 100000},
    {"start_columns", &Scenario::start_columns, 1, 100000},
    {"start_rows", &Scenario::start_rows, 1, 100000},
    {"drive_ramp", &Scenario::drive_ramp, 0, 1},
    {"contact_sub_steps", &Scenario::contact_sub_steps, 1, 100},
    {"chipmunk_contacts", &Scenario::chipmunk_contacts, 0, 1},
};

const RealField kRealFields[] = {
    {"duration", &Scenario::duration, 0.0, 1.0e7},
    {"arena_size", &Scenario::arena_size, 1.0, 100000.0},
    {"nest_radius", &Scenario::nest_radius, 0.01, 100.0},
    {"resource_radius", &Scenario::resource_radius, 0.001, 10.0},
    {"resource_spacing", &Scenario::resource_spacing, 0.001, 100.0},
    {"nest_clearance", &Scenario::nest_clearance, 0.0, 1000.0},
    {"resource_wall_margin", &Scenario::resource_wall_margin, 0.0, 100.0},
    {"pile_grid", &Scenario::pile_grid, 0.001, 100.0},
    {"jumble_period", &Scenario::jumble_period, 1.0, kInfinity},
    {"start_spacing", &Scenario::start_spacing, 0.0, 100.0},
    {"robot_radius", &Scenario::robot_radius, 0.001, 10.0},
    {"gripper_radius", &Scenario::gripper_radius, 0.0, 10.0},
    {"contact_friction", &Scenario::contact_friction, 0.0, 10.0},
    {"wheel_base", &Scenario::wheel_base, 0.001, 10.0},
    {"forward_speed", &Scenario::forward_speed, 0.001, 100.0},
    {"rotation_speed", &Scenario::rotation_speed, 0.001, 100.0},
    {"search_step", &Scenario::search_step, 0.001, 100.0},
    {"obstacle_range", &Scenario::obstacle_range, 0.0, 10.0},
    {"arrival_tolerance", &Scenario::arrival_tolerance, 0.0001, 10.0},
    {"heading_tolerance", &Scenario::heading_tolerance, 0.0001, kMaxHeadingTolerance},
    {"pickup_range", &Scenario::pickup_range, 0.001, 10.0},
    {"survey_radius", &Scenario::survey_radius, 0.001, 10.0},
    {"decision_period", &Scenario::decision_period, 0.001, 1000.0},
};

constexpr const char* kResourcesFileKey = "resources_file";
constexpr const char* kResourcesFileHashKey = "resources_file_hash";

std::vector<std::string> make_keys() {
  std::vector<std::string> keys;
  for (const auto& field : kWholeFields) keys.emplace_back(field.key);
  for (const auto& field : kRealFields) keys.emplace_back(field.key);
  keys.emplace_back(kResourcesFileKey);
  keys.emplace_back(kResourcesFileHashKey);
  return keys;
}

// Checks that need more than one setting.
void check_consistency(const Scenario& scenario, const std::string& source) {
  if (scenario.total_ticks() < 1)
    throw InputError(fmt::format("{}: duration = {} s is shorter than one tick (1 / ticks_per_second = {} s)", source,
                                 scenario.duration, 1.0 / scenario.ticks_per_second));
  // Every other time span is measured in ticks too.
  const double tick = 1.0 / scenario.ticks_per_second;
  for (const auto& [key, seconds] : {std::pair{"decision_period", scenario.decision_period},
                                     std::pair{"jumble_period", scenario.jumble_period}})
    if (seconds < tick)
      throw InputError(fmt::format("{}: {} = {} s is shorter than one tick (1 / ticks_per_second = {} s)", source, key,
                                   seconds, tick));
  if (scenario.start_columns * scenario.start_rows < scenario.robots)
    throw InputError(fmt::format("{}: the start grid start_columns x start_rows = {} x {} holds fewer than robots = {}; "
                                 "set start_columns and start_rows so that they hold it (or leave both out and the "
                                 "grid grows with robots)",
                                 source, scenario.start_columns, scenario.start_rows, scenario.robots));
  const double grid_half_width = (scenario.start_columns - 1) * scenario.start_spacing / 2 + scenario.robot_radius;
  const double grid_half_depth = (scenario.start_rows - 1) * scenario.start_spacing / 2 + scenario.robot_radius;
  if (grid_half_width >= scenario.half_size() || grid_half_depth >= scenario.half_size())
    throw InputError(fmt::format("{}: the start grid ({:.2f} m x {:.2f} m) does not fit in arena_size = {} m", source,
                                 2 * grid_half_width, 2 * grid_half_depth, scenario.arena_size));
  // Resources lie at least nest_clearance from the nest centre; a nest reaching
  // past that would cover resources, which count as delivered without a trip.
  if (scenario.nest_radius > scenario.nest_clearance)
    throw InputError(fmt::format("{}: nest_radius = {} m reaches past nest_clearance = {} m, so the nest would cover "
                                 "resources; keep nest_radius <= nest_clearance (raise nest_clearance with it)",
                                 source, scenario.nest_radius, scenario.nest_clearance));
  if (scenario.start_spacing < 2 * scenario.robot_radius)
    throw InputError(fmt::format("{}: start_spacing = {} m would overlap robots of robot_radius = {} m", source,
                                 scenario.start_spacing, scenario.robot_radius));
  check_motion(scenario, scenario.ticks_per_second, scenario.arrival_tolerance, scenario.heading_tolerance, source);
}

// When neither start_columns nor start_rows is given, the start grid grows to
// hold `robots` (3 columns for every 2 rows, as the default 6 x 4); it never
// shrinks, so every swarm that fits the default grid starts as before.
void grow_start_grid(Scenario& scenario) {
  if (scenario.start_columns * scenario.start_rows >= scenario.robots) return;
  const int columns = static_cast<int>(std::ceil(std::sqrt(1.5 * scenario.robots)));
  scenario.start_columns = std::max(scenario.start_columns, columns);
  scenario.start_rows = std::max(scenario.start_rows, (scenario.robots + scenario.start_columns - 1) / scenario.start_columns);
}

// resources_file: the layout it names replaces the distribution's placement,
// and the resource count is the file's. `directory` is where a relative path
// given in the scenario file is found from ("" for the working directory).
void read_resources_file(YamlReader& reader, const std::string& directory, Scenario& scenario) {
  const std::string hash = reader.text(kResourcesFileHashKey, "");
  const std::string given = reader.text(kResourcesFileKey, "");
  if (given.empty()) {
    if (!hash.empty())
      throw InputError(fmt::format("{}: {} is the hash of a resources_file's contents, but no resources_file is given",
                                   reader.where(kResourcesFileHashKey), kResourcesFileHashKey));
    return;
  }
  namespace fs = std::filesystem;
  fs::path path(given);
  const bool from_file = reader.where(kResourcesFileKey).rfind("--set ", 0) != 0;
  if (path.is_relative() && from_file && !directory.empty()) path = fs::path(directory) / path;
  const std::string file = fs::absolute(path).lexically_normal().string();
  const LayoutRules rules{scenario.half_size() - scenario.resource_wall_margin, scenario.nest_clearance,
                          scenario.resource_spacing};
  if (rules.limit <= 0)
    throw InputError(fmt::format("{}: resource_wall_margin = {} m leaves no room for resources in arena_size = {} m",
                                 reader.where(kResourcesFileKey), scenario.resource_wall_margin, scenario.arena_size));
  std::shared_ptr<ResourceLayout> layout;
  try {
    layout = std::make_shared<ResourceLayout>(read_resource_layout(file, rules, kMostResources));
  } catch (const InputError& error) {  // say which setting named the file
    throw InputError(fmt::format("{}: {}", reader.where(kResourcesFileKey), error.what()));
  }
  if (!hash.empty() && hash != layout->hash)
    throw InputError(fmt::format("{}: {} changed since this scenario was written (its contents now hash {}); restore "
                                 "the file, or start again with the file as it is now",
                                 reader.where(kResourcesFileHashKey), file, layout->hash));
  if (reader.given("resources") && scenario.resources != layout->count())
    throw InputError(fmt::format("{}: resources = {}, but {} holds {} resources (the count is the file's: leave "
                                 "resources out, or give the file's count)",
                                 reader.where("resources"), scenario.resources, file, layout->count()));
  scenario.resources = layout->count();
  scenario.resource_layout = std::move(layout);
}

Scenario read_scenario(YamlReader& reader, const std::string& directory) {
  Scenario scenario;
  const bool grid_given = reader.given("start_columns") || reader.given("start_rows");
  for (const auto& field : kWholeFields)
    scenario.*field.member =
        static_cast<int>(reader.whole(field.key, field.low, field.high, scenario.*field.member));
  for (const auto& field : kRealFields)
    scenario.*field.member = reader.real(field.key, field.low, field.high, scenario.*field.member);
  read_resources_file(reader, directory, scenario);
  reader.reject_unknown_keys();
  if (!grid_given) grow_start_grid(scenario);
  check_consistency(scenario, reader.source());
  return scenario;
}

}  // namespace

void check_motion(const Scenario& scenario, int ticks_per_second, double arrival_tolerance, double heading_tolerance,
                  const std::string& source) {
  // A drive of d metres runs ceil(d / step) + 1 ticks (the wheels keep their
  // speed one tick more), so it ends between one and two steps past its goal:
  // with a tolerance of one step or less, a robot overshoots, turns round and
  // overshoots again, and never comes to rest at its target.
  const double step = scenario.forward_speed / ticks_per_second;
  if (arrival_tolerance <= step)
    throw InputError(fmt::format(
        "{}: arrival_tolerance = {} m is not more than one drive step (forward_speed / ticks_per_second = {} / {} = "
        "{:.4g} m); a drive ends one to two steps past its goal, so a robot would never come to rest at a target "
        "(raise arrival_tolerance or ticks_per_second, or lower forward_speed)",
        source, arrival_tolerance, scenario.forward_speed, ticks_per_second, step));
  // With drive_ramp, a tick's drive ramps from the speed of the last tick's
  // command to this one's (docs/model.md, "Robots and physics"): the motion
  // table holds a ramp that ends within the tick, so the wheels must reach
  // forward_speed from rest in one.
  const ContactSettings body;
  const double reached = body.wheel_force / (body.mass + body.gripper_mass) / ticks_per_second;
  if (scenario.drive_ramp == 1 && scenario.forward_speed > reached)
    throw InputError(fmt::format(
        "{}: forward_speed = {} m/s is more than a foot-bot's wheels reach from rest in a tick at {} ticks a second "
        "({} N on {} kg of body and gripper: {:.4g} m/s); lower forward_speed or ticks_per_second, or set drive_ramp 0",
        source, scenario.forward_speed, ticks_per_second, body.wheel_force, body.mass + body.gripper_mass, reached));
  // A robot turns a whole number of ticks, each by `turn`: with the gap
  // between the headings it can reach wider than the tolerance band, most
  // bearings can never be faced and the robot turns back and forth in place.
  const double turn = 2 * scenario.rotation_speed / scenario.wheel_base / ticks_per_second;
  if (2 * heading_tolerance < turn)
    throw InputError(fmt::format(
        "{}: heading_tolerance = {} rad is less than half a tick's turn (2 x rotation_speed / wheel_base / "
        "ticks_per_second = 2 x {} / {} / {} = {:.4g} rad); a robot turns in steps that jump over the tolerance "
        "band, so it would turn in place instead of driving to its targets (raise heading_tolerance or "
        "ticks_per_second, or lower rotation_speed)",
        source, heading_tolerance, scenario.rotation_speed, scenario.wheel_base, ticks_per_second, turn));
}

const std::vector<std::string>& scenario_text_keys() {
  static const std::vector<std::string> keys = {kResourcesFileKey, kResourcesFileHashKey};
  return keys;
}

const std::vector<std::string>& scenario_keys() {
  static const std::vector<std::string> keys = make_keys();
  return keys;
}

const std::vector<std::string>& scenario_whole_number_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> whole;
    for (const auto& field : kWholeFields) whole.emplace_back(field.key);
    return whole;
  }();
  return keys;
}

Scenario load_scenario(const std::string& path, Overrides* overrides) {
  if (path.empty()) return default_scenario(overrides);
  YamlReader reader = YamlReader::load_file(path, overrides);
  return read_scenario(reader, std::filesystem::path(path).parent_path().string());
}

Scenario default_scenario(Overrides* overrides) {
  YamlReader reader = YamlReader::load_text("{}", "default scenario", overrides);
  return read_scenario(reader, "");
}

std::string scenario_to_yaml(const Scenario& scenario) {
  std::string text;
  for (const auto& field : kWholeFields) text += fmt::format("{}: {}\n", field.key, scenario.*field.member);
  for (const auto& field : kRealFields) text += fmt::format("{}: {}\n", field.key, scenario.*field.member);
  if (const auto& layout = scenario.resource_layout) {
    YAML::Emitter file;  // quoted only where YAML needs it (a ': ' or ' #' in the path)
    file << layout->file;
    text += fmt::format("{}: {}\n{}: {}\n", kResourcesFileKey, file.c_str(), kResourcesFileHashKey, layout->hash);
  }
  return text;
}

}  // namespace forage::sim
