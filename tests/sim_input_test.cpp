// Scenario and strategy files, and bad input: each error names the file, the
// line and what was expected, exits with status 2 and writes nothing.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/input_error.hpp"
#include "evaluators/trial_runner.hpp"
#include "evaluators/strategy_evaluation.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"
#include "tests/support/forage_process.hpp"

namespace forage {
namespace {

namespace fs = std::filesystem;

using Outcome = test_support::Result;
using test_support::forage;

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = fs::temp_directory_path() / ("forage_input_" + std::to_string(::getpid()) + "_" +
                                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(directory_);
  }
  void TearDown() override { fs::remove_all(directory_); }
  std::string write(const std::string& name, const std::string& text) {
    const auto path = directory_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  std::string csv() const { return (directory_ / "trials.csv").string(); }
  void expect_refused(const Outcome& outcome, const std::string& must_contain) {
    EXPECT_EQ(outcome.status, 2) << outcome.output;
    EXPECT_NE(outcome.output.find(must_contain), std::string::npos) << outcome.output;
    EXPECT_FALSE(fs::exists(csv())) << "a refused command must not write its output";
  }
  fs::path directory_;
};

TEST_F(BadInput, MisspelledScenarioKeyNamesFileLineAndSuggestion) {
  const auto scenario = write("scenario.yaml", "robots: 24\nrobtos: 30\n");
  const auto outcome = forage("evaluate CPFA_u -d uniform --scenario " + scenario + " --csv " + csv());
  expect_refused(outcome, scenario + ":2: unknown key 'robtos' (did you mean 'robots'?)");
}

TEST_F(BadInput, MalformedYamlNamesFileAndLine) {
  const auto scenario = write("scenario.yaml", "robots: 24\nduration: [1, 2\n");
  const auto outcome = forage("evaluate CPFA_u -d uniform --scenario " + scenario + " --csv " + csv());
  expect_refused(outcome, scenario + ":");
  EXPECT_NE(outcome.output.find("malformed YAML"), std::string::npos) << outcome.output;
}

TEST_F(BadInput, ProbabilityOutOfRangeNamesFileLineAndRange) {
  const auto strategy = write("bad.yaml",
                              "name: bad\nprobability_of_switching_to_search: 1.5\nprobability_of_returning_to_nest: 0\n"
                              "uninformed_search_variation: 0.1\nrate_of_informed_search_decay: 0.1\n"
                              "rate_of_site_fidelity: 1\nrate_of_laying_pheromone: 1\nrate_of_pheromone_decay: 1\n");
  const auto outcome = forage("evaluate " + strategy + " -d uniform --csv " + csv());
  expect_refused(outcome, strategy + ":2: 'probability_of_switching_to_search' must be in [0, 1], got 1.5");
}

TEST_F(BadInput, MissingParameterIsNamed) {
  const auto strategy = write("short.yaml", "name: short\nprobability_of_switching_to_search: 1\n");
  expect_refused(forage("evaluate " + strategy + " -d uniform --csv " + csv()),
                 "missing 'probability_of_returning_to_nest'");
}

TEST_F(BadInput, NegativeCountFromTheCommandLine) {
  expect_refused(forage("evaluate CPFA_u -d uniform --set resources=-5 --csv " + csv()),
                 "--set resources=-5: 'resources' must be a whole number in [1, 10000000], got -5");
}

TEST_F(BadInput, NegativeCountInAFile) {
  const auto scenario = write("scenario.yaml", "# a comment\nrobots: -3\n");
  expect_refused(forage("evaluate CPFA_u -d uniform --scenario " + scenario + " --csv " + csv()),
                 scenario + ":2: 'robots' must be a whole number in [1, 100000], got -3");
}

TEST_F(BadInput, UnknownDistribution) {
  expect_refused(forage("evaluate CPFA_u -d clusterd --csv " + csv()),
                 "unknown distribution 'clusterd' (did you mean 'clustered'?)");
}

TEST_F(BadInput, MissingFile) {
  const std::string missing = (directory_ / "nowhere.yaml").string();
  expect_refused(forage("evaluate " + missing + " -d uniform --csv " + csv()), missing + ": cannot open the file");
  expect_refused(forage("evaluate CPFA_u -d uniform --scenario " + missing + " --csv " + csv()),
                 missing + ": cannot open the file");
}

TEST_F(BadInput, UnknownSetKey) {
  expect_refused(forage("evaluate CPFA_u -d uniform --set robts=4 --csv " + csv()),
                 "unknown setting 'robts' (did you mean 'robots'?)");
}

TEST_F(BadInput, GoodRunWritesOneCsvRowPerTrial) {
  const auto outcome = forage("evaluate CPFA_u -d uniform --trials 3 --set duration=60 --csv " + csv());
  ASSERT_EQ(outcome.status, 0) << outcome.output;
  std::ifstream file(csv());
  std::string line;
  int lines = 0;
  while (std::getline(file, line)) lines += line.rfind('#', 0) != 0;  // '#' lines: provenance
  EXPECT_EQ(lines, 4);  // header + 3 trials
}

TEST(ShippedFiles, ScenarioFileEqualsTheBuiltInDefault) {
  const auto from_file = sim::load_scenario(FORAGE_SOURCE_DIR "/params/scenario.yaml", nullptr);
  EXPECT_EQ(sim::scenario_to_yaml(from_file), sim::scenario_to_yaml(sim::default_scenario()));
  EXPECT_EQ(from_file.robots, 24);
  EXPECT_EQ(from_file.resources, 1280);
  EXPECT_EQ(from_file.total_ticks(), 57600);
}

TEST(ShippedFiles, PublishedCpfaSetsLoadWithTheirValues) {
  const auto u = sim::load_strategy(FORAGE_SOURCE_DIR "/params/CPFA_u.yaml");
  const auto& p = std::get<sim::CpfaParameters>(u.strategy);
  EXPECT_EQ(u.name, "CPFA_u");
  EXPECT_EQ(p.uninformed_search_variation, 0.0395);
  EXPECT_EQ(p.rate_of_pheromone_decay, 0.30182);
  for (const char* name : {"CPFA_c", "CPFA_p", "CPFA_j", "CPFA_m"})
    EXPECT_NO_THROW(sim::load_strategy(std::string(FORAGE_SOURCE_DIR "/params/") + name + ".yaml")) << name;
  const auto m = std::get<sim::CpfaParameters>(sim::load_strategy(FORAGE_SOURCE_DIR "/params/CPFA_m.yaml").strategy);
  EXPECT_EQ(m.probability_of_switching_to_search, 0.1539);
  const auto adma = sim::load_strategy(FORAGE_SOURCE_DIR "/params/adma.yaml");
  ASSERT_TRUE(std::holds_alternative<sim::AdmaSettings>(adma.strategy));
  EXPECT_EQ(std::get<sim::AdmaSettings>(adma.strategy).clustered_strategy.rate_of_laying_pheromone, 1.1025);
}

TEST(Threads, OneAndTwoThreadsGiveIdenticalTrials) {
  sim::Scenario scenario = sim::default_scenario();
  scenario.duration = 600;
  const auto strategy = sim::load_strategy(FORAGE_SOURCE_DIR "/params/adma.yaml").strategy;
  evaluators::OpenMpTrialRunner one(1), two(2);
  const auto a = evaluators::evaluate_strategy(scenario, strategy, sim::Distribution::jumble, 6, 42, one);
  const auto b = evaluators::evaluate_strategy(scenario, strategy, sim::Distribution::jumble, 6, 42, two);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].delivery_hash, b[i].delivery_hash) << i;
    EXPECT_EQ(a[i].resources_delivered, b[i].resources_delivered) << i;
    EXPECT_EQ(a[i].collisions, b[i].collisions) << i;
  }
}

TEST(Threads, CommandLineCsvIsTheSameAtOneAndTwoThreads) {
  const auto one = forage("evaluate CPFA_p -d powerlaw --trials 4 --set duration=300 --threads 1 --json");
  const auto two = forage("evaluate CPFA_p -d powerlaw --trials 4 --set duration=300 --threads 2 --json");
  ASSERT_EQ(one.status, 0) << one.output;
  // Everything but the provenance (whose command line names --threads) is identical.
  const auto a = nlohmann::json::parse(one.output), b = nlohmann::json::parse(two.output);
  EXPECT_EQ(a.at("evaluations"), b.at("evaluations"));
  EXPECT_EQ(a.at("evaluations").at(0).at("runs").size(), 4u);
  EXPECT_NE(a.at("provenance").at("command"), b.at("provenance").at("command"));
}

}  // namespace
}  // namespace forage
