// forage fidelity: ARGoS's scores read from the run_cells.py CSV, forage's
// trials on the same scenario, the per-cell comparison and its three files.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/atomic_file.hpp"
#include "core/build_info.hpp"
#include "core/csv.hpp"
#include "core/input_error.hpp"
#include "experiments/fidelity.hpp"
#include "evaluators/strategy_evaluation.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"
#include "tests/support/forage_process.hpp"

namespace forage {
namespace {

namespace fs = std::filesystem;

constexpr const char* kHeader = "cell,algorithm,distribution,scenario,seed,resources_delivered,argos_seconds\n";

class Fidelity : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = fs::temp_directory_path() / ("forage_fidelity_" + std::to_string(::getpid()) + "_" +
                                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(directory_);
  }
  void TearDown() override { fs::remove_all(directory_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(directory_ / name) << text;
    return (directory_ / name).string();
  }
  void expect_refused(const std::string& csv, const std::string& must_contain) {
    const auto path = write("argos.csv", csv);
    try {
      evaluators::read_argos_runs(path);
      ADD_FAILURE() << "expected a refusal containing '" << must_contain << "'";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(path + ":" + must_contain), std::string::npos) << error.what();
    }
  }
  fs::path directory_;
};

sim::Scenario tiny_scenario() {
  Overrides overrides({"robots=6", "start_rows=1", "resources=60", "arena_size=8", "duration=240"});
  return sim::default_scenario(&overrides);
}

sim::StrategyFile shipped(const std::string& name) {
  return sim::load_strategy(std::string(FORAGE_SOURCE_DIR) + "/params/" + name + ".yaml");
}

TEST_F(Fidelity, ReadsRunsAndGroupsCellsByDistributionThenAlgorithm) {
  const auto path = write("argos.csv", std::string("# made by run_cells.py\n") + kHeader +
                                           "ddsa/clustered,ddsa,clustered,default,1,374,70\n"
                                           "ddsa/uniform,ddsa,uniform,default,1,456,40.5\n"
                                           "CPFA_u/uniform,CPFA_u,uniform,default,1,500,30\n"
                                           "ddsa/uniform,ddsa,uniform,default,2,470,41\n");
  const auto runs = evaluators::read_argos_runs(path);
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[3].seed, 2u);
  EXPECT_DOUBLE_EQ(runs[1].argos_seconds, 40.5);
  const auto cells = evaluators::group_cells(runs, path);
  ASSERT_EQ(cells.size(), 3u);
  EXPECT_EQ(cells[0].cell, "CPFA_u/uniform");
  EXPECT_EQ(cells[1].cell, "ddsa/uniform");
  EXPECT_EQ(cells[1].delivered, (std::vector<double>{456, 470}));
  EXPECT_EQ(cells[1].seeds, (std::vector<std::uint64_t>{1, 2}));
  EXPECT_EQ(cells[2].cell, "ddsa/clustered") << "uniform cells first, whatever order the runs finished in";
}

TEST_F(Fidelity, BadCsvNamesFileAndLine) {
  expect_refused("cell,seed\n", "1: expected the header");
  expect_refused(std::string(kHeader) + "a,CPFA_u,uniform,default,1,500\n", "2: expected 7 comma-separated columns");
  expect_refused(std::string(kHeader) + "a,CPFA_u,uniform,default,1,lots,3\n", "2: column resources_delivered");
  expect_refused(std::string(kHeader) + "a,CPFA_u,uniform,default,x,5,3\n", "2: column seed");
  expect_refused(std::string(kHeader) + "a,CPFA_u,uniform,default,1,5,3\na,CPFA_u,uniform,default,1,6,3\n",
                 "3: cell 'a' has seed 1 twice in scenario 'default'");
  expect_refused(std::string(kHeader) + "a,CPFA_u,uniform,default,1,5,3\na,CPFA_c,uniform,default,2,6,3\n",
                 "3: cell 'a' was CPFA_u");
  expect_refused(kHeader, " no runs after the header");
}

// The scenario of every run is in the file, so no run of one scenario is read as another's.
TEST_F(Fidelity, RunsWithoutTheirScenarioOrOfAnUnknownOneAreRefused) {
  expect_refused("cell,algorithm,distribution,seed,resources_delivered,argos_seconds\na,CPFA_u,uniform,1,5,3\n",
                 "1: this CSV has no scenario column");
  expect_refused(std::string(kHeader) + "a,CPFA_u,uniform,robots=48 wings=2,1,5,3\n", "2: scenario 'robots=48 wings=2'");
  expect_refused(std::string(kHeader) + "a,CPFA_u,uniform,robots48,1,5,3\n", "2: scenario 'robots48': 'robots48' is not KEY=VALUE");
  expect_refused(std::string(kHeader) + "a,CPFA_u,uniform,,1,5,3\n", "2: column 4 is empty");
}

TEST_F(Fidelity, RunsOfDifferentScenariosAreNeverPooled) {
  const auto path = write("argos.csv", std::string(kHeader) +
                                           "CPFA_u/uniform,CPFA_u,uniform,robots=48 duration=1800,1,300,25\n"
                                           "CPFA_u/uniform,CPFA_u,uniform,default,1,500,30\n"
                                           "CPFA_u/uniform,CPFA_u,uniform,robots=48 duration=1800,2,310,25\n"
                                           "CPFA_u/uniform,CPFA_u,uniform,robots=12,1,200,10\n");
  const auto cells = evaluators::group_cells(evaluators::read_argos_runs(path), path);
  ASSERT_EQ(cells.size(), 3u) << "one cell per scenario, even with the same seeds";
  EXPECT_EQ(cells[0].scenario_column, "default");
  EXPECT_EQ(cells[0].delivered, (std::vector<double>{500}));
  EXPECT_EQ(cells[1].scenario_column, "robots=12") << "then by swarm size";
  EXPECT_EQ(cells[2].delivered, (std::vector<double>{300, 310}));
  EXPECT_EQ(cells[2].scenario.robots, 48);
  EXPECT_EQ(cells[2].scenario.duration, 1800);
  EXPECT_EQ(cells[0].scenario.robots, sim::default_scenario().robots);
}

TEST_F(Fidelity, ComparesMeansAndToleranceAgainstForagesOwnTrials) {
  const auto scenario = tiny_scenario();
  const auto strategy = shipped("CPFA_u");
  evaluators::OpenMpTrialRunner runner(1);
  const auto forage_runs = evaluators::evaluate_strategy(scenario, strategy.strategy, sim::Distribution::uniform, 12, 5, runner);
  double forage_mean = 0;
  for (const auto& run : forage_runs) forage_mean += run.resources_delivered / 12.0;
  ASSERT_GT(forage_mean, 0.0) << "the tiny scenario must deliver something";

  // ARGoS's mean 5% below forage's (inside +-10%), and 20% below (outside).
  auto cell = [&](const char* name, double argos_mean) {
    evaluators::ArgosCell argos{name, "CPFA_u", "uniform", "tiny", scenario, {1, 2, 3},
                                {argos_mean - 1, argos_mean, argos_mean + 1}};
    return evaluators::FidelityInput{argos, strategy, sim::Distribution::uniform, {}};
  };
  const auto cells =
      evaluators::compare_with_argos({cell("close", forage_mean / 1.05), cell("far", forage_mean / 1.2)}, 12, 5, runner);
  ASSERT_EQ(cells.size(), 2u);
  EXPECT_NEAR(cells[0].ratio, 1.05, 1e-9);
  EXPECT_TRUE(cells[0].within_tolerance);
  EXPECT_NEAR(cells[1].ratio, 1.2, 1e-9);
  EXPECT_FALSE(cells[1].within_tolerance);
  EXPECT_EQ(cells[0].forage.size(), 12u);
  EXPECT_EQ(cells[0].argos_summary.count, 3u);
  EXPECT_DOUBLE_EQ(cells[0].p, analysis::welch_t_test(cells[0].forage, cells[0].argos).p_two_tailed);
  EXPECT_LT(cells[1].p, cells[0].p) << "further apart, smaller p";

  evaluators::OpenMpTrialRunner two(2);
  const auto again = evaluators::compare_with_argos({cell("close", forage_mean / 1.05)}, 12, 5, two);
  EXPECT_EQ(again[0].forage, cells[0].forage) << "same seed, same trials at any thread count";
}

// ARGoS runs on forage's own layouts (tools/argos/paired_layouts.py) are a cell of their own.
TEST_F(Fidelity, ALayoutColumnKeepsRunsOnForagesLayoutsApart) {
  const std::string header = "cell,algorithm,distribution,scenario,layout,seed,resources_delivered,argos_seconds\n";
  const auto path = write("argos.csv", header +
                                           "c,CPFA_c,clustered,default,forage,1,200,30\n"
                                           "c,CPFA_c,clustered,default,own,1,260,30\n"
                                           "c,CPFA_c,clustered,default,forage,2,210,\n");
  EXPECT_TRUE(std::isnan(evaluators::read_argos_runs(path)[2].argos_seconds)) << "an empty CPU time: not recorded";
  const auto cells = evaluators::group_cells(evaluators::read_argos_runs(path), path);
  ASSERT_EQ(cells.size(), 2u) << "the same seed on two layouts: two cells";
  EXPECT_EQ(cells[0].layout, evaluators::ArgosLayout::own) << "own layouts first";
  EXPECT_EQ(cells[0].delivered, (std::vector<double>{260}));
  EXPECT_EQ(cells[1].layout, evaluators::ArgosLayout::forage);
  EXPECT_EQ(cells[1].seeds, (std::vector<std::uint64_t>{1, 2}));
  expect_refused(header + "c,CPFA_c,clustered,default,theirs,1,200,30\n", "2: column layout: 'theirs' is not a layout");
  expect_refused(header + "c,CPFA_c,clustered,default,1,200,30\n", "2: expected 8 comma-separated columns");
  expect_refused(header + "c,CPFA_c,clustered,default,forage,1,200,30\nc,CPFA_c,clustered,default,forage,1,9,3\n",
                 "3: cell 'c' has seed 1 twice in scenario 'default' on forage's layouts");
}

// On shared layouts forage runs, per ARGoS seed S, the trial that laid that run's resources, and tests pair by pair.
TEST_F(Fidelity, OnSharedLayoutsEachArgosSeedMeetsTheTrialThatLaidItsResources) {
  const auto scenario = tiny_scenario();
  const auto strategy = shipped("CPFA_u");
  evaluators::OpenMpTrialRunner runner(1);
  const std::vector<std::uint64_t> seeds{3, 7, 11, 12};
  std::vector<double> expected;
  for (const auto s : seeds)
    expected.push_back(static_cast<double>(
        evaluators::evaluate_strategy(scenario, strategy.strategy, sim::Distribution::uniform, 1, s, runner)
            .front()
            .resources_delivered));
  evaluators::ArgosCell argos{"shared", "CPFA_u", "uniform", "tiny", scenario, seeds, {20, 25, 30, 22},
                              evaluators::ArgosLayout::forage};
  const auto cells =
      evaluators::compare_with_argos({{argos, strategy, sim::Distribution::uniform, {}}}, 100, 5, runner);
  ASSERT_EQ(cells.size(), 1u);
  EXPECT_EQ(cells[0].forage, expected) << "one forage run per ARGoS seed, whatever --forage-trials says";
  EXPECT_DOUBLE_EQ(cells[0].p, analysis::paired_t_test(cells[0].forage, cells[0].argos).p_two_tailed);
  EXPECT_LE(cells[0].ratio_ci95.low, cells[0].ratio);
  EXPECT_GE(cells[0].ratio_ci95.high, cells[0].ratio);
  evaluators::FidelityProvenance provenance{"0.1.0", "abc", "argos.csv", "robots: 24\n", 100, 5};
  const auto md = evaluators::fidelity_markdown(cells, provenance);
  EXPECT_NE(md.find("on the same layouts"), std::string::npos) << md;
  EXPECT_NE(md.find("| paired t p |"), std::string::npos) << md;
  const auto csv = evaluators::fidelity_csv(cells, provenance);
  EXPECT_NE(csv.find(",tiny,forage,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",paired t,"), std::string::npos) << csv;
}

TEST_F(Fidelity, OneArgosRunHasNoSpreadAndNoTest) {
  evaluators::OpenMpTrialRunner runner(1);
  evaluators::ArgosCell argos{"one", "CPFA_u", "uniform", "tiny", tiny_scenario(), {4}, {10}};
  const auto cells =
      evaluators::compare_with_argos({{argos, shipped("CPFA_u"), sim::Distribution::uniform, {}}}, 4, 1, runner);
  EXPECT_TRUE(std::isnan(cells[0].p));
  evaluators::FidelityProvenance provenance{"0.1.0", "abc", "argos.csv", "robots: 24\n", 4, 1};
  const auto md = evaluators::fidelity_markdown(cells, provenance);
  EXPECT_NE(md.find("| one | 10.0 (n 1) | 4 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| n/a |"), std::string::npos) << md;
}

// The shipped reference is data the docs' tables are made from: it must read, and hold 20 runs a cell at 12 to 48 robots.
// A cell of the swarm-size table: the default scenario, or it with only the
// swarm size and the duration changed (the reference also holds other starts).
static bool in_swarm_size_table(const std::string& scenario_column) {
  std::istringstream settings(scenario_column);
  for (std::string setting; settings >> setting;)
    if (setting != "default" && setting.rfind("robots=", 0) != 0 && setting.rfind("duration=", 0) != 0) return false;
  return true;
}

TEST(FidelityReference, TheShippedReferenceReadsAndHoldsTwentyRunsInEveryCellOfTheSwarmSizeTable) {
  const std::string path = std::string(FORAGE_SOURCE_DIR) + "/docs/fidelity-argos-reference.csv";
  const auto cells = evaluators::group_cells(evaluators::read_argos_runs(path), path);
  int own = 0;
  for (const auto& cell : cells) {
    if (cell.layout != evaluators::ArgosLayout::own || !in_swarm_size_table(cell.scenario_column)) continue;
    ++own;
    EXPECT_GE(cell.delivered.size(), 20u) << cell.cell << " in scenario " << cell.scenario_column;
  }
  EXPECT_GE(own, 9 + 4 + 4 + 4) << "the default nine cells and four each at 12, 48 and 96 robots";
}

TEST(FidelitySeeds, RunsOfConsecutiveSeedsAreJoined) {
  EXPECT_EQ(evaluators::describe_seeds({3, 1, 2, 5, 7, 8}), "1-3 5 7-8");
  EXPECT_EQ(evaluators::describe_seeds({9}), "9");
  EXPECT_EQ(evaluators::describe_seeds({}), "");
}

using test_support::forage_in;

TEST_F(Fidelity, HelpExampleWritesTableCsvAndPicture) {
  write("reference.csv", std::string(kHeader) + "CPFA_u/uniform,CPFA_u,uniform,default,1,500,30\n"
                                                "CPFA_u/uniform,CPFA_u,uniform,default,2,510,31\n"
                                                "CPFA_u/uniform,CPFA_u,uniform,default,3,505,29\n");
  const auto help = forage_in("fidelity --help", directory_);
  const std::string example = "forage fidelity --argos reference.csv --out fidelity --forage-trials 10";
  ASSERT_NE(help.output.find(example), std::string::npos) << help.output;
  const auto outcome = forage_in(example.substr(std::string("forage ").size()), directory_);
  ASSERT_EQ(outcome.status, 0) << outcome.output;

  const auto md = read_whole_file((directory_ / "fidelity" / "fidelity.md").string());
  EXPECT_NE(md.find(std::string("commit ") + forage_commit()), std::string::npos) << md;
  EXPECT_NE(md.find("| CPFA_u/uniform | 505.0 (SD 5.0, CI ["), std::string::npos) << md;
  EXPECT_NE(md.find("trials per cell"), std::string::npos) << md;
  EXPECT_NE(md.find("robots: 24"), std::string::npos) << "the scenario is recorded\n" << md;

  std::istringstream csv(read_whole_file((directory_ / "fidelity" / "fidelity.csv").string()));
  std::string line, header, row;
  while (std::getline(csv, line))
    if (line.rfind("#", 0) != 0) (header.empty() ? header : row) = line;
  EXPECT_EQ(header.substr(0, 30), "cell,strategy,distribution,sce");
  EXPECT_EQ(row.rfind("CPFA_u/uniform,CPFA_u,uniform,default,own,24,3600,3,505.0000,5.0000,", 0), 0u) << row;
  EXPECT_NE(row.find(",1-3,10,"), std::string::npos) << row;
  EXPECT_GT(fs::file_size(directory_ / "fidelity" / "fidelity.png"), 1000u);
  EXPECT_FALSE(fs::exists(directory_ / "fidelity" / "fidelity-by-swarm-size.png")) << "one swarm size: no such picture";

  // A second run refuses to replace the result unless told to.
  const auto before = read_whole_file((directory_ / "fidelity" / "fidelity.md").string());
  const auto again = forage_in(example.substr(std::string("forage ").size()), directory_);
  EXPECT_EQ(again.status, 2) << again.output;
  EXPECT_NE(again.output.find("--force"), std::string::npos) << again.output;
  EXPECT_EQ(read_whole_file((directory_ / "fidelity" / "fidelity.md").string()), before);
  EXPECT_EQ(forage_in(example.substr(std::string("forage ").size()) + " --force", directory_).status, 0);
}

TEST_F(Fidelity, UnknownStrategyOrDistributionIsRefusedBeforeAnyTrial) {
  write("bad.csv", std::string(kHeader) + "x,CPFA_u,sideways,default,1,500,30\nx,CPFA_u,sideways,default,2,500,30\n");
  const auto outcome = forage_in("fidelity --argos bad.csv --out out", directory_);
  EXPECT_EQ(outcome.status, 2) << outcome.output;
  EXPECT_NE(outcome.output.find("bad.csv: cell 'x'"), std::string::npos) << outcome.output;
  EXPECT_FALSE(fs::exists(directory_ / "out"));
}

TEST_F(Fidelity, SeveralSwarmSizesGetTheirOwnTablesAndAPictureAgainstSwarmSize) {
  std::string csv = kHeader;
  for (int seed = 1; seed <= 3; ++seed) {
    csv += fmt::format("CPFA_u/uniform,CPFA_u,uniform,robots=6 duration=120,{},{},1\n", seed, 20 + seed);
    csv += fmt::format("CPFA_u/uniform,CPFA_u,uniform,robots=12 duration=120,{},{},1\n", seed, 40 + seed);
  }
  write("sizes.csv", csv);
  const auto outcome = forage_in("fidelity --argos sizes.csv --out sizes --forage-trials 3", directory_);
  ASSERT_EQ(outcome.status, 0) << outcome.output;
  const auto md = read_whole_file((directory_ / "sizes" / "fidelity.md").string());
  EXPECT_NE(md.find("### Scenario: robots=6 duration=120 (6 robots, 120 s)"), std::string::npos) << md;
  EXPECT_NE(md.find("### Scenario: robots=12 duration=120 (12 robots, 120 s)"), std::string::npos) << md;
  EXPECT_LT(md.find("robots=6 duration"), md.find("robots=12 duration")) << "smaller swarms first";
  EXPECT_GT(fs::file_size(directory_ / "sizes" / "fidelity-by-swarm-size.png"), 1000u);
  // There is no --set: the CSV says each run's scenario.
  const auto with_set = forage_in("fidelity --argos sizes.csv --out other --set robots=6", directory_);
  EXPECT_NE(with_set.status, 0);
  EXPECT_FALSE(fs::exists(directory_ / "other"));
}

// A reference CSV whose every row carries the same long list of settings (a model setting under study
// added to each): the box plot says the shared settings once in its title, so its labels still fit.
TEST_F(Fidelity, SettingsEveryScenarioSharesDoNotCrowdThePictureOut) {
  const std::string shared =
      "start_spacing=0.3 gripper_radius=0 drive_ramp=0 contact_sub_steps=1 contact_friction=0.7 chipmunk_contacts=0 "
      "wheel_base=0.14 search_step=0.08 obstacle_range=0.1";
  std::string csv = kHeader;
  for (int seed = 1; seed <= 2; ++seed)
    for (const char* robots : {"robots=6", "robots=7"})
      csv += fmt::format("CPFA_u/uniform,CPFA_u,uniform,{} duration=60 {},{},{},1\n", robots, shared, seed, 5 + seed);
  write("long.csv", csv);
  const auto outcome = forage_in("fidelity --argos long.csv --out long --forage-trials 2", directory_);
  ASSERT_EQ(outcome.status, 0) << outcome.output;
  EXPECT_GT(fs::file_size(directory_ / "long" / "fidelity.png"), 1000u);
}

// A comparison that was cut resumes: each cell's trials are kept in fidelity-trials.csv as the cell ends,
// and the same command again runs only the cells not kept, with the same results as a run never cut.
TEST_F(Fidelity, ACutComparisonResumesAtTheCellItWasRunning) {
  const std::string first = std::string(kHeader) + "CPFA_u/uniform,CPFA_u,uniform,robots=6 duration=60,1,5,1\n"
                                                   "CPFA_u/uniform,CPFA_u,uniform,robots=6 duration=60,2,6,1\n";
  const std::string both = first + "ddsa/uniform,ddsa,uniform,robots=6 duration=60,1,7,1\n"
                                   "ddsa/uniform,ddsa,uniform,robots=6 duration=60,2,8,1\n";
  write("both.csv", both);
  const auto whole = forage_in("fidelity --argos both.csv --out whole --forage-trials 3", directory_);
  ASSERT_EQ(whole.status, 0) << whole.output;
  // Cut after the first cell: what a run of the first cell alone leaves, without its results.
  write("reference.csv", first);
  ASSERT_EQ(forage_in("fidelity --argos reference.csv --out cut --forage-trials 3", directory_).status, 0);
  for (const char* name : {"fidelity.csv", "fidelity.md", "fidelity.png"}) fs::remove(directory_ / "cut" / name);
  write("reference.csv", both);
  const auto resumed = forage_in("fidelity --argos reference.csv --out cut --forage-trials 3", directory_);
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("1 of 2 cells' trials reused"), std::string::npos) << resumed.output;
  const auto table = [&](const char* run) {
    std::string rows;
    for (const auto& line : csv_lines(read_whole_file((directory_ / run / "fidelity.csv").string()))) rows += line + "\n";
    return rows;
  };
  EXPECT_EQ(table("cut"), table("whole"));
  // Other trials (another trial count) are not those kept: nothing is reused.
  const auto more = forage_in("fidelity --argos reference.csv --out cut --forage-trials 4 --force", directory_);
  ASSERT_EQ(more.status, 0) << more.output;
  EXPECT_EQ(more.output.find("reused"), std::string::npos) << more.output;
}

TEST_F(Fidelity, KeptTrialsThatWereEditedAreRefusedAndAnotherBuildsAreNotReused) {
  const auto path = (directory_ / "fidelity-trials.csv").string();
  {
    evaluators::FidelityTrials kept(path, "0.1.0", "commit-a");
    kept.keep({"CPFA_u/uniform xxh64:0123", "robots=6", "CPFA_u", "11 12 13", {5, 6, 7}});
  }
  const evaluators::FidelityTrials read_back(path, "0.1.0", "commit-a");
  const auto* found = read_back.find("CPFA_u/uniform xxh64:0123");
  ASSERT_NE(found, nullptr);
  EXPECT_EQ(*found, (std::vector<double>{5, 6, 7}));
  EXPECT_EQ(evaluators::FidelityTrials(path, "0.1.0", "commit-b").find("CPFA_u/uniform xxh64:0123"), nullptr);
  std::string text = read_whole_file(path);
  text.replace(text.find("5 6 7"), 5, "5 9 7");
  std::ofstream(path, std::ios::trunc) << text;
  try {
    evaluators::FidelityTrials damaged(path, "0.1.0", "commit-a");
    ADD_FAILURE() << "an edited file was read";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(path + ": its last line is not the hash"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace forage
