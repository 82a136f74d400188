// The scenario setting resources_file (docs/model.md section 3): the starting
// resources read from a CSV of x,y. A trial then starts from exactly the
// file's resources whatever its seed; the seed drives the robots. Bad files
// are refused naming the file, the line and what was expected (exit 2,
// nothing written), and a run directory whose layout file changed is not
// resumed.
#include <gtest/gtest.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/input_error.hpp"
#include "evaluators/mpi_wire.hpp"
#include "evaluators/strategy_evaluation.hpp"
#include "evaluators/trial_runner.hpp"
#include "sim/placement.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy_library.hpp"
#include "sim/world.hpp"
#include "tests/support/forage_process.hpp"

namespace forage {
namespace {

namespace fs = std::filesystem;
using test_support::forage;
using test_support::scratch;

// Three piles of 4 x 4 on a 0.15 m grid, 3 m to 9 m from the nest: 48
// resources that obey the default scenario's placement rules.
std::string pile_layout() {
  std::string text = "x,y\n";
  for (const auto& [cx, cy] : {std::pair{3.0, 0.5}, std::pair{-6.0, 4.0}, std::pair{2.0, -9.0}})
    for (int i = 0; i < 16; ++i) text += fmt::format("{},{}\n", cx + (i % 4) * 0.15, cy + (i / 4) * 0.15);
  return text;
}

class ResourcesFile : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = scratch(::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(directory_);
  }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path path = directory_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path.string();
  }
  // The default scenario with `settings` as --set would give them.
  static sim::Scenario scenario_with(const std::vector<std::string>& settings) {
    Overrides overrides(settings);
    sim::Scenario scenario = sim::default_scenario(&overrides);
    overrides.reject_unused(sim::scenario_keys());
    return scenario;
  }
  // The InputError message reading `text` as a layout gives.
  std::string refusal(const std::string& text, std::vector<std::string> settings = {}) {
    settings.push_back("resources_file=" + write("layout.csv", text));
    try {
      scenario_with(settings);
    } catch (const InputError& error) {
      return error.what();
    }
    ADD_FAILURE() << "accepted:\n" << text;
    return "";
  }
  std::string layout_path() const { return (directory_ / "layout.csv").string(); }
  fs::path directory_;
};

TEST_F(ResourcesFile, TrialsStartFromTheFilesResourcesWhateverTheSeed) {
  const std::string file = write("piles.csv", "# a comment\n\n" + pile_layout() + "# trailing comment\n");
  const sim::Scenario scenario = scenario_with({"resources_file=" + file, "robots=6"});
  EXPECT_EQ(scenario.resources, 48);  // the file's count
  ASSERT_TRUE(scenario.resource_layout);
  const auto strategy = sim::find_strategy_option("CPFA_c").file.strategy;
  for (const std::uint64_t seed : {1u, 2u, 99u}) {
    const sim::World world(scenario, strategy, sim::Distribution::clustered, seed);
    ASSERT_EQ(world.resources().placed(), 48) << seed;
    EXPECT_EQ(world.resources().x(0), 3.0);
    EXPECT_EQ(world.resources().y(0), 0.5);
    EXPECT_EQ(world.resources().x(47), 2.0 + 3 * 0.15);
    EXPECT_EQ(world.resources().y(47), -9.0 + 3 * 0.15);
  }
  // Without the file the same seeds place other resources.
  sim::Scenario placed = scenario_with({"resources=48", "robots=6"});
  const sim::World world(placed, strategy, sim::Distribution::clustered, 1);
  EXPECT_NE(world.resources().x(0), 3.0);
}

TEST_F(ResourcesFile, TheSeedStillDrivesTheRobots) {
  const sim::Scenario scenario =
      scenario_with({"resources_file=" + write("piles.csv", pile_layout()), "robots=6", "duration=1800"});
  const auto strategy = sim::find_strategy_option("CPFA_c").file.strategy;
  const auto a = sim::run_trial(scenario, strategy, sim::Distribution::clustered, 1);
  const auto again = sim::run_trial(scenario, strategy, sim::Distribution::clustered, 1);
  const auto b = sim::run_trial(scenario, strategy, sim::Distribution::clustered, 2);
  EXPECT_EQ(a.delivery_hash, again.delivery_hash);
  EXPECT_EQ(a.distance_driven, again.distance_driven);
  // Another seed, other searches on the same resources (deliveries from piles 3-9 m out are few, so the
  // paths tell the runs apart).
  EXPECT_NE(a.distance_driven, b.distance_driven);
  EXPECT_GT(a.resources_delivered + b.resources_delivered, 0);
  EXPECT_EQ(a.initial_resources, 48);
  EXPECT_STREQ(a.placed_distribution, "clustered");
}

// The file replaces the placement and nothing else: a trial on the layout its
// own seed placed, written out exactly, is that trial.
TEST_F(ResourcesFile, ATrialOnItsOwnLayoutIsTheSameTrial) {
  sim::Scenario placed = scenario_with({"robots=6", "duration=600", "resources=200", "arena_size=10"});
  const auto strategy = sim::find_strategy_option("CPFA_c").file.strategy;
  for (const std::uint64_t seed : {3u, 4u}) {
    std::string text = "x,y\n";
    {
      const sim::World world(placed, strategy, sim::Distribution::clustered, seed);
      for (int i = 0; i < world.resources().placed(); ++i)
        text += fmt::format("{},{}\n", world.resources().x(i), world.resources().y(i));  // shortest exact form
    }
    const sim::Scenario from_file = scenario_with({"robots=6", "duration=600", "arena_size=10",
                                                   "resources_file=" + write(fmt::format("seed-{}.csv", seed), text)});
    const auto a = sim::run_trial(placed, strategy, sim::Distribution::clustered, seed);
    const auto b = sim::run_trial(from_file, strategy, sim::Distribution::clustered, seed);
    EXPECT_GT(a.resources_delivered, 0) << seed;
    EXPECT_EQ(a.delivery_hash, b.delivery_hash) << seed;
    EXPECT_EQ(a.collisions, b.collisions) << seed;
    EXPECT_EQ(a.initially_isolated_resources, b.initially_isolated_resources) << seed;
  }
}

TEST_F(ResourcesFile, OneAndTwoThreadsAndTheMpiWireGiveIdenticalTrials) {
  const sim::Scenario scenario =
      scenario_with({"resources_file=" + write("piles.csv", pile_layout()), "robots=6", "duration=300"});
  const auto strategy = sim::find_strategy_option("CPFA_c").file.strategy;
  evaluators::OpenMpTrialRunner one(1), two(2);
  const auto a = evaluators::evaluate_strategy(scenario, strategy, sim::Distribution::clustered, 4, 7, one);
  const auto b = evaluators::evaluate_strategy(scenario, strategy, sim::Distribution::clustered, 4, 7, two);
  // What an MPI worker runs: the scenario as it comes off the wire.
  const std::vector<evaluators::TrialTask> tasks = {{&strategy, sim::Distribution::clustered, 1}};
  const auto bytes = evaluators::wire::encode_batch(1, 1, scenario, tasks);
  const auto batch = evaluators::wire::decode_batch(bytes.data(), bytes.size());
  ASSERT_TRUE(batch.scenario.resource_layout);
  EXPECT_EQ(batch.scenario.resource_layout->x, scenario.resource_layout->x);
  EXPECT_EQ(batch.scenario.resource_layout->y, scenario.resource_layout->y);
  EXPECT_EQ(sim::scenario_to_yaml(batch.scenario), sim::scenario_to_yaml(scenario));
  const auto seeds = evaluators::trial_seeds(7, 4);
  ASSERT_EQ(a.size(), 4u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].delivery_hash, b[i].delivery_hash) << i;
    EXPECT_EQ(a[i].collisions, b[i].collisions) << i;
    const auto worker = sim::run_trial(batch.scenario, strategy, sim::Distribution::clustered, seeds[i]);
    EXPECT_EQ(worker.delivery_hash, a[i].delivery_hash) << i;
  }
}

TEST_F(ResourcesFile, TheScenarioTextNamesTheFileAndItsHashAndReadsBack) {
  // A path YAML must quote (": " in it) survives the round trip.
  const std::string file = write("field: map #1.csv", pile_layout());
  const sim::Scenario scenario = scenario_with({"resources_file=" + file});
  const std::string text = sim::scenario_to_yaml(scenario);
  EXPECT_NE(text.find("resources: 48\n"), std::string::npos) << text;
  EXPECT_NE(text.find("resources_file: \"" + fs::absolute(file).string() + "\"\n"), std::string::npos) << text;
  EXPECT_NE(text.find("resources_file_hash: " + content_hash(pile_layout()) + "\n"), std::string::npos) << text;
  const sim::Scenario again = sim::load_scenario(write("scenario.yaml", text), nullptr);
  EXPECT_EQ(sim::scenario_to_yaml(again), text);
  // The file's bytes changed since the text was written: refused, naming it.
  write("field: map #1.csv", pile_layout() + "# an edit\n");
  try {
    sim::load_scenario((directory_ / "scenario.yaml").string(), nullptr);
    ADD_FAILURE() << "a changed layout file was accepted";
  } catch (const InputError& error) {
    // The error names the line of resources_file_hash, wherever the scenario text puts it.
    const auto hash_at = text.find("resources_file_hash: ");
    const auto line = std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(hash_at), '\n') + 1;
    EXPECT_NE(std::string(error.what())
                  .find("scenario.yaml:" + std::to_string(line) + ": " + fs::absolute(file).string() +
                        " changed since this scenario was written"),
              std::string::npos)
        << error.what();
  }
}

TEST_F(ResourcesFile, ARelativePathIsFoundFromTheScenarioFileOrTheWorkingDirectory) {
  fs::create_directories(directory_ / "maps");
  write("maps/piles.csv", pile_layout());
  const std::string scenario_file = write("maps/scenario.yaml", "resources_file: piles.csv\nrobots: 6\n");
  const sim::Scenario from_file = sim::load_scenario(scenario_file, nullptr);
  ASSERT_TRUE(from_file.resource_layout);
  EXPECT_EQ(from_file.resource_layout->file, (directory_ / "maps" / "piles.csv").lexically_normal().string());
  // A --set is the command line's: from the working directory.
  const fs::path here = fs::current_path();
  fs::current_path(directory_);
  Overrides overrides({"resources_file=maps/piles.csv"});
  const sim::Scenario from_set = sim::default_scenario(&overrides);
  fs::current_path(here);
  ASSERT_TRUE(from_set.resource_layout);
  EXPECT_EQ(from_set.resource_layout->file, from_file.resource_layout->file);
  // A missing file is named with the line that gave it.
  const std::string wrong = write("maps/wrong.yaml", "robots: 6\nresources_file: piles.cvs\n");
  try {
    sim::load_scenario(wrong, nullptr);
    ADD_FAILURE() << "a missing layout file was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what())
                  .find(wrong + ":2: " + (directory_ / "maps" / "piles.cvs").string() + ": cannot open the file"),
              std::string::npos)
        << error.what();
  }
}

TEST_F(ResourcesFile, BadFilesAreRefusedNamingTheFileTheLineAndWhatWasExpected) {
  const std::string at = layout_path() + ":";
  const struct {
    std::string text;
    std::string expected;
  } cases[] = {
      {"", layout_path() + ": empty: expected the header 'x,y'"},
      {"# only a comment\n", layout_path() + ": empty: expected the header 'x,y'"},
      {"x,y\n", layout_path() + ": no resources: expected a line x,y per resource"},
      {"1,2\n", at + "1: expected the header 'x,y' (a line per resource follows), got '1,2'"},
      {"x;y\n1;2\n", at + "1: expected the header 'x,y'"},
      {"x,y\n1\n", at + "2: expected two numbers x,y, got '1'"},
      {"x,y\n1,2,3\n", at + "2: expected two numbers x,y, got '1,2,3'"},
      {"x,y\n1,2\nabc,2\n", at + "3: x must be a number (metres), got 'abc'"},
      {"x,y\n1,\n", at + "2: y must be a number (metres), got ''"},
      {"x,y\n1,2m\n", at + "2: y must be a number (metres), got '2m'"},
      {"x,y\nnan,1\n", at + "2: x must be a finite number (metres), got 'nan'"},
      {"x,y\n1,inf\n", at + "2: y must be a finite number (metres), got 'inf'"},
      {"x,y\n1,2\n14.9,0\n", at + "3: the resource at (14.9, 0) lies outside the placement area, |x| and |y| at most "
                                  "14.815 m"},
      {"x,y\n0,-20\n", at + "2: the resource at (0, -20) lies outside the placement area"},
      {"x,y\n0.2,0.1\n", at + "2: the resource at (0.2, 0.1) lies 0.2236 m from the nest centre, inside "
                              "nest_clearance = 0.3 m"},
      {"x,y\n1,1\n2,2\n1.05,1.05\n", at + "4: the resource at (1.05, 1.05) is closer than resource_spacing = 0.1 m to "
                                          "the one on line 2"},
  };
  for (const auto& c : cases) EXPECT_NE(refusal(c.text).find(c.expected), std::string::npos) << refusal(c.text);
  // Within the tolerance of a file's 9 digits: accepted.
  EXPECT_NO_THROW(scenario_with({"resources_file=" + write("edge.csv", "x,y\n14.8150000001,0\n0.2999999999,0\n")}));
  // The settings the messages name admit the resources.
  EXPECT_NO_THROW(scenario_with({"resources_file=" + write("near.csv", "x,y\n0.25,0.1\n1,1\n1.05,1.05\n"),
                                 "nest_clearance=0.26", "resource_spacing=0.05"}));
}

TEST_F(ResourcesFile, TheSettingsAroundTheFileAreChecked) {
  const std::string file = write("piles.csv", pile_layout());
  const auto message = [&](const std::vector<std::string>& settings) -> std::string {
    try {
      scenario_with(settings);
    } catch (const InputError& error) {
      return error.what();
    }
    return "accepted";
  };
  const std::string absent = (directory_ / "absent.csv").string();
  EXPECT_NE(message({"resources_file=" + absent})
                .find("--set resources_file=" + absent + ": " + absent + ": cannot open the file (no such file)"),
            std::string::npos)
      << message({"resources_file=" + absent});
  EXPECT_NE(message({"resources_file=" + file, "resources=1280"})
                .find("--set resources=1280: resources = 1280, but " + file + " holds 48 resources"),
            std::string::npos);
  EXPECT_EQ(message({"resources_file=" + file, "resources=48"}), "accepted");
  EXPECT_NE(message({"resources_file_hash=xxh64:0000000000000000"}).find("but no resources_file is given"),
            std::string::npos);
  EXPECT_NE(message({"resources_file=" + file, "resources_file_hash=xxh64:0000000000000000"})
                .find(file + " changed since this scenario was written (its contents now hash " +
                      content_hash(pile_layout()) + ")"),
            std::string::npos);
  // jumble and mystery draw their own layouts.
  const sim::Scenario scenario = scenario_with({"resources_file=" + file});
  EXPECT_NO_THROW(sim::check_placement_feasible(scenario, sim::Distribution::powerlaw));
  for (const auto distribution : {sim::Distribution::jumble, sim::Distribution::mystery})
    EXPECT_THROW(sim::check_placement_feasible(scenario, distribution), InputError);
}

TEST_F(ResourcesFile, TheCommandLineRefusesABadFileWithStatusTwoAndWritesNothing) {
  const std::string layout = write("layout.csv", "x,y\n1,2\n3,four\n");
  const std::string csv = (directory_ / "trials.csv").string();
  const auto outcome = forage("evaluate CPFA_c -d clustered --trials 2 --set resources_file=" + layout + " --csv " + csv);
  EXPECT_EQ(outcome.status, 2) << outcome.output;
  EXPECT_NE(outcome.output.find(layout + ":3: y must be a number (metres), got 'four'"), std::string::npos)
      << outcome.output;
  EXPECT_FALSE(fs::exists(csv));
  const auto jumble = forage("evaluate CPFA_c -d jumble --trials 2 --set resources_file=" +
                             write("piles.csv", pile_layout()) + " --csv " + csv);
  EXPECT_EQ(jumble.status, 2) << jumble.output;
  EXPECT_NE(jumble.output.find("jumble draws its own layouts"), std::string::npos) << jumble.output;
  EXPECT_FALSE(fs::exists(csv));
}

TEST_F(ResourcesFile, OutputsNameTheFileAndARunDirectoryWhoseFileChangedIsNotResumed) {
  const std::string layout = write("piles.csv", pile_layout());
  const std::string run = (directory_ / "run").string();
  const std::string settings = " --set resources_file=" + layout +
                               " --set robots=6 --set duration=60 --set population=4 --set elites=1 --set trials=1";
  const auto first = forage("evolve -d clustered --threads 1 --out " + run + settings + " --set generations=1");
  ASSERT_EQ(first.status, 0) << first.output;
  const std::string config = read_whole_file(run + "/config.yaml");
  EXPECT_NE(config.find("resources_file=" + layout + " resources_file_hash=" + content_hash(pile_layout())),
            std::string::npos)
      << config;  // the provenance line
  const std::string history = read_whole_file(run + "/history.csv");
  EXPECT_NE(history.find("resources_file=" + layout), std::string::npos) << history.substr(0, 2000);
  // The same file: the run goes on.
  const auto resumed = forage("resume " + run + " --generations 2 --threads 1");
  EXPECT_EQ(resumed.status, 0) << resumed.output;
  // A changed file: refused, with or without --force, and the run is untouched.
  write("piles.csv", pile_layout() + "9,9\n");
  const std::string checkpoint = read_whole_file(run + "/checkpoint.bin");
  for (const std::string force : {"", " --force"}) {
    const auto refused = forage("resume " + run + " --generations 3 --threads 1" + force);
    EXPECT_EQ(refused.status, 2) << refused.output;
    EXPECT_NE(refused.output.find(layout + " changed since this scenario was written"), std::string::npos)
        << refused.output;
  }
  EXPECT_EQ(read_whole_file(run + "/checkpoint.bin"), checkpoint);
}

TEST_F(ResourcesFile, AComparisonDirectoryWhoseFileChangedIsNotResumed) {
  const std::string layout = write("piles.csv", pile_layout());
  const fs::path out = directory_ / "comparison";
  const std::string command = "compare --out " + out.string() +
                              " --distributions clustered --algorithms CPFA_c,CPFA_u -n 40 --threads 1 --set robots=6 "
                              "--set duration=600 --set resources_file=" + layout;
  // Killed once its plan is written: an unfinished comparison.
  ASSERT_TRUE(test_support::kill_when(command, [&] { return fs::exists(out / "compare_plan.json"); }));
  const std::string plan = read_whole_file((out / "compare_plan.json").string());
  EXPECT_NE(plan.find(content_hash(pile_layout())), std::string::npos) << plan;
  write("piles.csv", pile_layout() + "9,9\n");
  const auto again = forage("compare --resume " + out.string() + " --threads 1");
  EXPECT_EQ(again.status, 2) << again.output;
  EXPECT_NE(again.output.find(layout + " changed since this scenario was written"), std::string::npos) << again.output;
  // Restored: it resumes.
  write("piles.csv", pile_layout());
  const auto restored = forage("compare --resume " + out.string() + " --threads 1");
  EXPECT_EQ(restored.status, 0) << restored.output;
}

}  // namespace
}  // namespace forage
