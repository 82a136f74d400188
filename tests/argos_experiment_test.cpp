// The ARGoS experiment file: parsed back, every value the cross-check relies
// on is the scenario's or the strategy's (docs/fidelity.md lists the mapping).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>

#include <pugixml.hpp>

#include "core/input_error.hpp"
#include "interop/argos_experiment.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"
#include "tests/support/forage_process.hpp"

namespace forage {
namespace {

namespace fs = std::filesystem;

sim::StrategyFile shipped(const std::string& name) {
  return sim::load_strategy(std::string(FORAGE_SOURCE_DIR) + "/params/" + name + ".yaml");
}

struct Parsed {
  pugi::xml_document document;
  pugi::xml_node root;
};

void parse(Parsed& parsed, const std::string& xml) {
  const auto result = parsed.document.load_string(xml.c_str(), pugi::parse_default | pugi::parse_comments);
  ASSERT_TRUE(result) << result.description() << "\n" << xml;
  parsed.root = parsed.document.child("argos-configuration");
  ASSERT_TRUE(parsed.root) << xml;
}

double number(pugi::xml_node node, const char* attribute) {
  const auto value = node.attribute(attribute);
  EXPECT_TRUE(value) << "missing attribute " << attribute << " on <" << node.name() << ">";
  return std::stod(value.value());
}

std::string text(pugi::xml_node node, const char* attribute) { return node.attribute(attribute).value(); }

sim::Scenario changed_scenario() {
  sim::Scenario scenario;
  scenario.robots = 30;
  scenario.resources = 600;
  scenario.clusters = 3;
  scenario.arena_size = 20.0;
  scenario.duration = 900.0;
  scenario.ticks_per_second = 8;
  scenario.start_spacing = 0.4;
  scenario.search_step = 0.12;
  scenario.forward_speed = 0.2;
  scenario.pickup_range = 0.15;
  return scenario;
}

TEST(ArgosExperiment, CpfaCarriesTheScenarioAndTheParameters) {
  const auto scenario = changed_scenario();
  const auto strategy = shipped("CPFA_c");
  interop::ArgosExperimentOptions options;
  options.seed = 7;
  options.library_directory = "/plugins/cpfa";
  Parsed xml;
  parse(xml, interop::argos_experiment_xml(scenario, strategy, sim::Distribution::clustered, options));

  const auto experiment = xml.root.child("framework").child("experiment");
  EXPECT_EQ(number(experiment, "ticks_per_second"), 8);
  EXPECT_EQ(number(experiment, "random_seed"), 7);
  EXPECT_EQ(number(experiment, "length"), 0) << "CPFA-ARGoS's loop functions end the run";

  const auto controller = xml.root.child("controllers").child("CPFA_controller");
  EXPECT_EQ(text(controller, "id"), "CPFA");
  EXPECT_EQ(text(controller, "library"), "/plugins/cpfa/libCPFA_controller");
  const auto settings = controller.child("params").child("settings");
  EXPECT_DOUBLE_EQ(number(settings, "SearchStepSize"), 0.12);
  EXPECT_DOUBLE_EQ(number(settings, "RobotForwardSpeed"), 20.0) << "cm/s";
  EXPECT_NEAR(number(settings, "RobotRotationSpeed"), scenario.rotation_speed * 100, 1e-9)
      << "the wheel speed turning in place, in cm/s";
  EXPECT_DOUBLE_EQ(number(settings, "FoodDistanceTolerance"), 0.15);

  const auto loop = xml.root.child("loop_functions");
  EXPECT_EQ(text(loop, "library"), "/plugins/cpfa/libCPFA_loop_functions");
  EXPECT_EQ(text(loop, "label"), "CPFA_loop_functions");
  const auto cpfa = loop.child("CPFA");
  const auto& p = std::get<sim::CpfaParameters>(strategy.strategy);
  EXPECT_DOUBLE_EQ(number(cpfa, "ProbabilityOfSwitchingToSearching"), p.probability_of_switching_to_search);
  EXPECT_DOUBLE_EQ(number(cpfa, "ProbabilityOfReturningToNest"), p.probability_of_returning_to_nest);
  EXPECT_NEAR(number(cpfa, "UninformedSearchVariation"), p.uninformed_search_variation * 180 / std::numbers::pi, 1e-12)
      << "CPFA-ARGoS reads omega in degrees; forage stores radians";
  EXPECT_GT(p.uninformed_search_variation, 0.0);
  EXPECT_DOUBLE_EQ(number(cpfa, "RateOfInformedSearchDecay"), p.rate_of_informed_search_decay);
  EXPECT_DOUBLE_EQ(number(cpfa, "RateOfSiteFidelity"), p.rate_of_site_fidelity);
  EXPECT_DOUBLE_EQ(number(cpfa, "RateOfLayingPheromone"), p.rate_of_laying_pheromone);
  EXPECT_DOUBLE_EQ(number(cpfa, "RateOfPheromoneDecay"), p.rate_of_pheromone_decay);
  EXPECT_EQ(number(cpfa, "PrintFinalScore"), 1) << "run_cells.py reads the printed score";

  const auto world = loop.child("settings");
  EXPECT_EQ(number(world, "MaxSimTimeInSeconds"), 900);
  EXPECT_EQ(number(world, "FoodDistribution"), 1);
  EXPECT_EQ(number(world, "FoodItemCount"), 600);
  EXPECT_EQ(number(world, "NumberOfClusters"), 3);
  EXPECT_EQ(number(world, "ClusterWidthX") * number(world, "ClusterLengthY"), 200) << "600 resources in 3 clusters";
  EXPECT_DOUBLE_EQ(number(world, "FoodRadius"), scenario.resource_radius);

  const auto arena = xml.root.child("arena");
  EXPECT_EQ(text(arena, "size"), "20, 20, 1");
  EXPECT_FALSE(arena.child("box")) << "the lab's arenas have no walls";
  const auto distribute = arena.child("distribute");
  EXPECT_EQ(text(distribute.child("position"), "method"), "grid");
  EXPECT_EQ(text(distribute.child("position"), "distances"), "0.4, 0.4, 0");
  EXPECT_EQ(text(distribute.child("position"), "layout"), "6, 5, 1") << "30 robots, 6 columns: 5 rows";
  EXPECT_EQ(number(distribute.child("entity"), "quantity"), 30);
  EXPECT_EQ(text(distribute.child("entity").child("foot-bot"), "id"), "CPFA_");
  EXPECT_EQ(text(distribute.child("entity").child("foot-bot").child("controller"), "config"), "CPFA");
  EXPECT_EQ(text(xml.root.child("physics_engines").child("dynamics2d"), "id"), "dyn2d");
}

TEST(ArgosExperiment, DefaultScenarioDistributionsAndLabPaths) {
  const sim::Scenario scenario;
  const auto strategy = shipped("CPFA_u");
  const std::pair<sim::Distribution, int> codes[] = {
      {sim::Distribution::uniform, 0}, {sim::Distribution::clustered, 1}, {sim::Distribution::powerlaw, 2}};
  for (const auto& [distribution, code] : codes) {
    Parsed xml;
    parse(xml, interop::argos_experiment_xml(scenario, strategy, distribution, {}));
    const auto world = xml.root.child("loop_functions").child("settings");
    EXPECT_EQ(number(world, "FoodDistribution"), code);
    EXPECT_EQ(number(world, "FoodItemCount"), 1280);
    EXPECT_EQ(number(world, "ClusterWidthX"), 16);
    EXPECT_EQ(number(world, "ClusterLengthY"), 20);
    EXPECT_EQ(number(world, "MaxSimTimeInSeconds"), 3600);
    EXPECT_EQ(text(xml.root.child("arena").child("distribute").child("position"), "layout"), "6, 4, 1");
    EXPECT_EQ(text(xml.root.child("controllers").child("CPFA_controller"), "library"),
              "build/source/CPFA/libCPFA_controller");
    EXPECT_EQ(number(xml.root.child("framework").child("experiment"), "ticks_per_second"), 16);
  }
}

TEST(ArgosExperiment, DdsaUsesItsOwnTicksGapAndBounds) {
  sim::Scenario scenario;
  scenario.duration = 1800;
  interop::ArgosExperimentOptions options;
  options.seed = 3;
  options.library_directory = "/plugins/ddsa";
  options.generated_by = "made by a test";
  Parsed xml;
  parse(xml, interop::argos_experiment_xml(scenario, shipped("ddsa"), sim::Distribution::powerlaw, options));
  std::string comments;
  for (auto node = xml.document.first_child(); node; node = node.next_sibling())
    if (node.type() == pugi::node_comment) comments += node.value();
  EXPECT_NE(comments.find("made by a test"), std::string::npos) << "what made the file is its first comment";

  const auto experiment = xml.root.child("framework").child("experiment");
  EXPECT_EQ(number(experiment, "ticks_per_second"), 32) << "DDSA-ARGoS needs 32 ticks/s for its 1 cm tolerance";
  EXPECT_EQ(number(experiment, "length"), 1800) << "DDSA-ARGoS's loop functions have no time limit";
  const auto controller = xml.root.child("controllers").child("DSA_controller");
  EXPECT_EQ(text(controller, "library"), "/plugins/ddsa/libDSA_controller");
  const auto settings = controller.child("params").child("settings");
  EXPECT_EQ(number(settings, "NumberOfRobots"), 24);
  EXPECT_DOUBLE_EQ(number(settings, "SearcherGap"), 0.18);
  EXPECT_EQ(number(settings, "ProbTargetDetection"), 1);
  EXPECT_EQ(number(settings, "NumberOfSpirals"), interop::ddsa_spiral_circuits(24, 0.18, 15.0));
  const auto world = xml.root.child("loop_functions").child("DDSA");
  EXPECT_EQ(text(xml.root.child("loop_functions"), "label"), "DSA_loop_functions");
  EXPECT_EQ(number(world, "FoodDistribution"), 2);
  EXPECT_EQ(number(world, "FoodItemCount"), 1280);
  EXPECT_DOUBLE_EQ(number(world, "FoodBoundsWidth"), 30 - 2 * 0.085);
  EXPECT_DOUBLE_EQ(number(world, "NestRadius"), 0.25);
  EXPECT_EQ(text(xml.root.child("arena").child("distribute").child("entity").child("foot-bot"), "id"), "DSA_");
}

TEST(ArgosExperiment, SpiralCircuitsCoverTheArena) {
  // Robot 1 of 24 at 0.18 m: circuit c's legs reach about (c * 24) gaps out.
  const int circuits = interop::ddsa_spiral_circuits(24, 0.18, 15.0);
  EXPECT_GE(circuits * 24 * 0.18, 15.0 - 24 * 0.18);
  EXPECT_LE((circuits - 1) * 24 * 0.18, 15.0 + 24 * 0.18);
  EXPECT_GT(interop::ddsa_spiral_circuits(24, 0.18, 30.0), circuits);
  EXPECT_LT(interop::ddsa_spiral_circuits(48, 0.18, 15.0), circuits);
}

TEST(ArgosExperiment, ClusterSidesAreTheSquarestFactorPair) {
  EXPECT_EQ(interop::cpfa_cluster_sides(320).width_x, 16);
  EXPECT_EQ(interop::cpfa_cluster_sides(320).length_y, 20);
  EXPECT_EQ(interop::cpfa_cluster_sides(64).width_x, 8);
  EXPECT_EQ(interop::cpfa_cluster_sides(64).length_y, 8);
  EXPECT_EQ(interop::cpfa_cluster_sides(7).width_x, 1);
  EXPECT_EQ(interop::cpfa_cluster_sides(7).length_y, 7);
}

TEST(ArgosExperiment, SameInputsSameText) {
  const sim::Scenario scenario;
  const auto a = interop::argos_experiment_xml(scenario, shipped("CPFA_u"), sim::Distribution::uniform, {});
  const auto b = interop::argos_experiment_xml(scenario, shipped("CPFA_u"), sim::Distribution::uniform, {});
  EXPECT_EQ(a, b);
  interop::ArgosExperimentOptions other_seed;
  other_seed.seed = 2;
  EXPECT_NE(a, interop::argos_experiment_xml(scenario, shipped("CPFA_u"), sim::Distribution::uniform, other_seed));
}

void expect_refused(const sim::Scenario& scenario, const std::string& strategy, sim::Distribution distribution,
                    const std::string& must_contain) {
  try {
    interop::argos_experiment_xml(scenario, shipped(strategy), distribution, {});
    ADD_FAILURE() << "expected a refusal containing '" << must_contain << "'";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(must_contain), std::string::npos) << error.what();
  }
}

TEST(ArgosExperiment, RefusesWhatThePluginsCannotExpress) {
  const sim::Scenario scenario;
  expect_refused(scenario, "adma", sim::Distribution::uniform, "ADMA has no ARGoS plugin");
  expect_refused(scenario, "CPFA_u", sim::Distribution::jumble, "not jumble");
  auto uneven = scenario;
  uneven.resources = 1281;
  expect_refused(uneven, "CPFA_c", sim::Distribution::clustered, "do not split into 4 clusters");
  auto big_nest = scenario;
  big_nest.nest_radius = 0.5;
  expect_refused(big_nest, "CPFA_u", sim::Distribution::uniform, "nest_radius");
  auto clusters = scenario;
  clusters.clusters = 8;
  expect_refused(clusters, "ddsa", sim::Distribution::clustered, "DDSA-ARGoS always places 4 clusters");
  auto grid = scenario;
  grid.pile_grid = 0.2;
  expect_refused(grid, "CPFA_u", sim::Distribution::powerlaw, "pile_grid");
  auto from_file = scenario;  // the plugins would place their own resources instead
  auto layout = std::make_shared<sim::ResourceLayout>();
  layout->x = {1.0};
  layout->y = {1.0};
  from_file.resources = 1;
  from_file.resource_layout = layout;
  expect_refused(from_file, "CPFA_c", sim::Distribution::clustered, "resources_file: the ARGoS plugins place their own");
}

using test_support::forage_in;

TEST(ArgosXmlCommand, HelpExampleWritesAParsableFile) {
  const auto directory = fs::temp_directory_path() / ("forage_argos_xml_" + std::to_string(::getpid()));
  fs::create_directories(directory);
  const auto help = forage_in("argos-xml --help", directory);
  const std::string example = "forage argos-xml CPFA_u -d clustered --seed 3 --out cpfa_u_clustered_3.argos";
  ASSERT_NE(help.output.find(example), std::string::npos) << help.output;
  const auto outcome = forage_in(example.substr(std::string("forage ").size()), directory);
  ASSERT_EQ(outcome.status, 0) << outcome.output;
  pugi::xml_document document;
  ASSERT_TRUE(document.load_file((directory / "cpfa_u_clustered_3.argos").c_str()));
  const auto root = document.child("argos-configuration");
  EXPECT_EQ(std::string(root.child("framework").child("experiment").attribute("random_seed").value()), "3");
  EXPECT_EQ(std::string(root.child("loop_functions").child("settings").attribute("FoodDistribution").value()), "1");

  const auto refused = forage_in("argos-xml adma -d uniform --out adma.argos", directory);
  EXPECT_EQ(refused.status, 2) << refused.output;
  EXPECT_NE(refused.output.find("ADMA has no ARGoS plugin"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(directory / "adma.argos"));
  fs::remove_all(directory);
}

}  // namespace
}  // namespace forage
