#include "interop/argos_experiment.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include <fmt/format.h>
#include <pugixml.hpp>

#include "core/input_error.hpp"
#include "sim/ddsa_controller.hpp"

namespace forage::interop {

namespace {

// What the plugins hard-code, and the foot-bot's geometry.
constexpr double kFootBotRadius = 0.085;
constexpr double kCpfaNestRadius = 0.25;
constexpr double kDdsaResourceRadius = 0.05;
constexpr int kDdsaClusters = 4;

// Shortest text that reads back as the same double.
std::string number(double value) { return fmt::format("{}", value); }

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); }

void refuse(const std::string& setting, const std::string& what) {
  throw InputError(fmt::format("{}: {}", setting, what));
}

void set(pugi::xml_node node, const char* name, const std::string& value) {
  node.append_attribute(name).set_value(value.c_str());
}

void check_expressible(const sim::Scenario& scenario, const sim::StrategyFile& strategy,
                       sim::Distribution distribution) {
  if (std::holds_alternative<sim::AdmaSettings>(strategy.strategy))
    refuse("strategy " + strategy.name, "ADMA has no ARGoS plugin; only CPFA sets (CPFA-ARGoS) and DDSA (DDSA-ARGoS)");
  if (distribution != sim::Distribution::uniform && distribution != sim::Distribution::clustered &&
      distribution != sim::Distribution::powerlaw)
    refuse("--distribution", fmt::format("the ARGoS plugins place only uniform, clustered and powerlaw resources, not {}",
                                         sim::distribution_name(distribution)));
  if (scenario.resource_layout)
    refuse("resources_file", "the ARGoS plugins place their own resources; to run ARGoS on a layout file, use "
                             "tools/argos/trace.sh --resources FILE (docs/fidelity.md)");
  if (!same(scenario.robot_radius, kFootBotRadius))
    refuse("robot_radius", fmt::format("ARGoS's foot-bot has a radius of {} m, got {}", kFootBotRadius,
                                       scenario.robot_radius));
  if (!same(scenario.pile_grid, 3 * scenario.resource_radius))
    refuse("pile_grid", fmt::format("the plugins lay piles on a grid of 3 resource radii ({} m), got {}",
                                    3 * scenario.resource_radius, scenario.pile_grid));
  const bool ddsa = std::holds_alternative<sim::DdsaSettings>(strategy.strategy);
  if (ddsa) {
    if (!same(scenario.resource_radius, kDdsaResourceRadius))
      refuse("resource_radius", fmt::format("DDSA-ARGoS's resource radius is fixed at {} m, got {}",
                                            kDdsaResourceRadius, scenario.resource_radius));
    if (distribution == sim::Distribution::clustered && scenario.clusters != kDdsaClusters)
      refuse("clusters", fmt::format("DDSA-ARGoS always places {} clusters, got {}", kDdsaClusters, scenario.clusters));
  } else {
    if (!same(scenario.nest_radius, kCpfaNestRadius))
      refuse("nest_radius", fmt::format("CPFA-ARGoS's nest radius is fixed at {} m, got {}", kCpfaNestRadius,
                                        scenario.nest_radius));
    if (distribution == sim::Distribution::clustered && scenario.resources % scenario.clusters != 0)
      refuse("resources", fmt::format("CPFA-ARGoS places equal clusters: {} resources do not split into {} clusters",
                                      scenario.resources, scenario.clusters));
  }
}

int food_distribution_code(sim::Distribution distribution) {
  switch (distribution) {
    case sim::Distribution::clustered: return 1;
    case sim::Distribution::powerlaw: return 2;
    default: return 0;
  }
}

std::string library(const ArgosExperimentOptions& options, const char* lab_directory, const char* name) {
  const std::string directory = options.library_directory.empty() ? lab_directory : options.library_directory;
  return directory + "/" + name;
}

void add_framework(pugi::xml_node root, int ticks_per_second, double length, std::uint64_t seed) {
  auto framework = root.append_child("framework");
  set(framework.append_child("system"), "threads", "0");
  auto experiment = framework.append_child("experiment");
  set(experiment, "length", number(length));
  set(experiment, "ticks_per_second", std::to_string(ticks_per_second));
  set(experiment, "random_seed", std::to_string(seed));
}

// The foot-bot's sensors and actuators, as in the lab's experiment files.
void add_devices(pugi::xml_node controller) {
  set(controller.append_child("actuators").append_child("differential_steering"), "implementation", "default");
  auto sensors = controller.append_child("sensors");
  auto proximity = sensors.append_child("footbot_proximity");
  set(proximity, "implementation", "default");
  set(proximity, "show_rays", "false");
  set(sensors.append_child("positioning"), "implementation", "default");
  set(sensors.append_child("footbot_motor_ground"), "implementation", "rot_z_only");
}

// Speeds in the plugins' units: cm/s forward, and the wheel speed (cm/s)
// turning the foot-bot in place.
void add_motion_settings(pugi::xml_node settings, const sim::Scenario& scenario) {
  set(settings, "SearchStepSize", number(scenario.search_step));
  set(settings, "RobotForwardSpeed", number(scenario.forward_speed * 100.0));
  set(settings, "RobotRotationSpeed", number(scenario.rotation_speed * 100.0));
  set(settings, "FoodDistanceTolerance", number(scenario.pickup_range));
  set(settings, "DestinationNoiseStdev", "0");
  set(settings, "PositionNoiseStdev", "0");
  set(settings, "ResultsDirectoryPath", "results/");
}

// The arena as in the lab's files: no walls, floor coloured by the loop
// functions, robots on a grid centred on the nest facing +x.
void add_arena(pugi::xml_node root, const sim::Scenario& scenario, const char* id_prefix, const char* config) {
  auto arena = root.append_child("arena");
  set(arena, "size", fmt::format("{}, {}, 1", number(scenario.arena_size), number(scenario.arena_size)));
  set(arena, "center", "0, 0, 0.5");
  auto floor = arena.append_child("floor");
  set(floor, "id", "floor");
  set(floor, "source", "loop_functions");
  set(floor, "pixels_per_meter", "10");
  auto distribute = arena.append_child("distribute");
  auto position = distribute.append_child("position");
  set(position, "method", "grid");
  set(position, "center", "0, 0, 0");
  set(position, "distances", fmt::format("{}, {}, 0", number(scenario.start_spacing), number(scenario.start_spacing)));
  const int rows = std::max(scenario.start_rows, (scenario.robots + scenario.start_columns - 1) / scenario.start_columns);
  set(position, "layout", fmt::format("{}, {}, 1", scenario.start_columns, rows));
  auto orientation = distribute.append_child("orientation");
  set(orientation, "method", "constant");
  set(orientation, "values", "0, 0, 0");
  auto entity = distribute.append_child("entity");
  set(entity, "quantity", std::to_string(scenario.robots));
  set(entity, "max_trials", "100");
  auto footbot = entity.append_child("foot-bot");
  set(footbot, "id", id_prefix);
  set(footbot.append_child("controller"), "config", config);

  auto engine = root.append_child("physics_engines").append_child("dynamics2d");
  set(engine, "id", "dyn2d");
  root.append_child("media");
  root.append_child("visualization");
}

void add_cpfa(pugi::xml_node root, const sim::Scenario& scenario, const sim::CpfaParameters& cpfa,
              sim::Distribution distribution, const ArgosExperimentOptions& options) {
  // CPFA-ARGoS's loop functions end the run at MaxSimTimeInSeconds; ARGoS's
  // own length stays 0 (unlimited), as in the lab's files.
  add_framework(root, scenario.ticks_per_second, 0, options.seed);
  auto controller = root.append_child("controllers").append_child("CPFA_controller");
  set(controller, "id", "CPFA");
  set(controller, "library", library(options, "build/source/CPFA", "libCPFA_controller"));
  add_devices(controller);
  auto settings = controller.append_child("params").append_child("settings");
  set(settings, "TargetDistanceTolerance", number(scenario.arrival_tolerance));
  set(settings, "TargetAngleTolerance", number(scenario.heading_tolerance));
  set(settings, "NestDistanceTolerance", number(scenario.arrival_tolerance));
  set(settings, "NestAngleTolerance", number(scenario.heading_tolerance));
  add_motion_settings(settings, scenario);

  auto loop = root.append_child("loop_functions");
  set(loop, "library", library(options, "build/source/CPFA", "libCPFA_loop_functions"));
  set(loop, "label", "CPFA_loop_functions");
  auto parameters = loop.append_child("CPFA");
  set(parameters, "ProbabilityOfSwitchingToSearching", number(cpfa.probability_of_switching_to_search));
  set(parameters, "ProbabilityOfReturningToNest", number(cpfa.probability_of_returning_to_nest));
  // forage stores omega in radians; CPFA-ARGoS reads degrees and converts back.
  set(parameters, "UninformedSearchVariation", number(cpfa.uninformed_search_variation * 180.0 / std::numbers::pi));
  set(parameters, "RateOfInformedSearchDecay", number(cpfa.rate_of_informed_search_decay));
  set(parameters, "RateOfSiteFidelity", number(cpfa.rate_of_site_fidelity));
  set(parameters, "RateOfLayingPheromone", number(cpfa.rate_of_laying_pheromone));
  set(parameters, "RateOfPheromoneDecay", number(cpfa.rate_of_pheromone_decay));
  set(parameters, "PrintFinalScore", "1");

  const ClusterSides sides = cpfa_cluster_sides(scenario.resources / std::max(1, scenario.clusters));
  auto world = loop.append_child("settings");
  set(world, "MaxSimTimeInSeconds", number(scenario.duration));
  set(world, "MaxSimCounter", "1");
  set(world, "VariableFoodPlacement", "0");
  set(world, "OutputData", "0");
  set(world, "DrawDensityRate", "4");
  set(world, "DrawIDs", "0");
  set(world, "DrawTrails", "0");
  set(world, "DrawTargetRays", "0");
  set(world, "FoodDistribution", std::to_string(food_distribution_code(distribution)));
  set(world, "FoodItemCount", std::to_string(scenario.resources));
  set(world, "NumberOfClusters", std::to_string(scenario.clusters));
  set(world, "ClusterWidthX", std::to_string(sides.width_x));
  set(world, "ClusterLengthY", std::to_string(sides.length_y));
  set(world, "PowerRank", "4");  // read but unused: CPFA-ARGoS derives the tiers from FoodItemCount
  set(world, "FoodRadius", number(scenario.resource_radius));
  set(world, "NestRadius", number(scenario.nest_radius));
  set(world, "NestElevation", "0.01");
  add_arena(root, scenario, "CPFA_", "CPFA");
}

void add_ddsa(pugi::xml_node root, const sim::Scenario& scenario, sim::Distribution distribution,
              const ArgosExperimentOptions& options) {
  // DDSA-ARGoS's loop functions have no time limit: ARGoS's length ends the run.
  add_framework(root, options.ddsa_ticks_per_second, scenario.duration, options.seed);
  auto controller = root.append_child("controllers").append_child("DSA_controller");
  set(controller, "id", "DSA");
  set(controller, "library", library(options, "build/source/DSA", "libDSA_controller"));
  add_devices(controller);
  auto settings = controller.append_child("params").append_child("settings");
  set(settings, "ProbTargetDetection", "1");  // forage's robots see every resource in reach
  set(settings, "NumberOfRobots", std::to_string(scenario.robots));
  set(settings, "NumberOfSpirals",
      std::to_string(ddsa_spiral_circuits(scenario.robots, options.ddsa_searcher_gap, scenario.half_size())));
  set(settings, "NestDistanceTolerance", "0.01");
  set(settings, "NestAngleTolerance", "0.05");
  set(settings, "TargetDistanceTolerance", "0.01");
  set(settings, "TargetAngleTolerance", "0.05");
  set(settings, "SearcherGap", number(options.ddsa_searcher_gap));
  add_motion_settings(settings, scenario);

  auto loop = root.append_child("loop_functions");
  set(loop, "library", library(options, "build/source/DSA", "libDSA_loop_functions"));
  set(loop, "label", "DSA_loop_functions");
  auto world = loop.append_child("DDSA");
  set(world, "PrintFinalScore", "1");
  set(world, "FoodItemCount", std::to_string(scenario.resources));
  set(world, "FoodDistribution", std::to_string(food_distribution_code(distribution)));
  set(world, "NestRadius", number(scenario.nest_radius));
  // Resources within reach of a robot's centre, as CPFA-ARGoS's forage range.
  const double food_bounds = scenario.arena_size - 2 * kFootBotRadius;
  set(world, "FoodBoundsWidth", number(food_bounds));
  set(world, "FoodBoundsHeight", number(food_bounds));
  add_arena(root, scenario, "DSA_", "DSA");
}

}  // namespace

ClusterSides cpfa_cluster_sides(int per_cluster) {
  if (per_cluster < 1) return {0, 0};
  int width = static_cast<int>(std::floor(std::sqrt(static_cast<double>(per_cluster))));
  while (per_cluster % width != 0) --width;
  return {width, per_cluster / width};
}

int ddsa_spiral_circuits(int robots, double gap, double half_size) {
  sim::SpiralCursor cursor;
  while (std::abs(cursor.x) <= half_size && std::abs(cursor.y) <= half_size)
    sim::advance_spiral(cursor, 1, robots, gap);
  return cursor.circuit + (cursor.leg > 0 ? 1 : 0);
}

std::string argos_experiment_xml(const sim::Scenario& scenario, const sim::StrategyFile& strategy,
                                 sim::Distribution distribution, const ArgosExperimentOptions& options) {
  check_expressible(scenario, strategy, distribution);
  if (options.seed == 0) refuse("--seed", "ARGoS takes random_seed 0 as 'seed from the clock'; give 1 or more");
  pugi::xml_document document;
  auto declaration = document.append_child(pugi::node_declaration);
  declaration.append_attribute("version").set_value("1.0");
  declaration.append_attribute("encoding").set_value("utf-8");
  if (!options.generated_by.empty())
    document.append_child(pugi::node_comment).set_value((" " + options.generated_by + " ").c_str());
  document.append_child(pugi::node_comment)
      .set_value(fmt::format(" strategy {} on {}; scenario: {} robots, {} resources, {} x {} m, {} s; seed {} ",
                             strategy.name, sim::distribution_name(distribution), scenario.robots, scenario.resources,
                             number(scenario.arena_size), number(scenario.arena_size), number(scenario.duration),
                             options.seed)
                     .c_str());
  auto root = document.append_child("argos-configuration");
  if (std::holds_alternative<sim::DdsaSettings>(strategy.strategy))
    add_ddsa(root, scenario, distribution, options);
  else
    add_cpfa(root, scenario, std::get<sim::CpfaParameters>(strategy.strategy), distribution, options);
  std::ostringstream text;
  document.save(text, "  ", pugi::format_default, pugi::encoding_utf8);
  return text.str();
}

}  // namespace forage::interop
