// Issue 14, input files: every input a careless user can give is refused with
// exit 2, naming the file and line (or the option) and what was expected, and
// nothing is written; none crashes, hangs or runs with a silently wrong value.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "core/input_error.hpp"
#include "core/yaml_reader.hpp"
#include "ga/checkpoint.hpp"
#include "sim/resource_field.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"
#include "tests/support/forage_process.hpp"

namespace forage {
namespace {

namespace fs = std::filesystem;

using Outcome = test_support::Result;

// `timeout` turns a hang (the old reading of a FIFO) into a failure, not a stuck suite.
Outcome run_forage(const std::string& arguments) {
  return test_support::run_shell("timeout -s KILL 60 " + test_support::forage_binary() + " " + arguments);
}

// With environment assignments before the command ("" for none); a command
// starting with "bash" is run as given, otherwise it is forage's arguments.
Outcome run_forage_with(const std::string& environment, const std::string& command) {
  const std::string program = command.rfind("bash", 0) == 0 ? command : test_support::forage_binary() + " " + command;
  return test_support::run_shell(environment + " timeout -s KILL 60 " + program);
}

class Refusal : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = fs::temp_directory_path() / ("forage_hardening_" + std::to_string(::getpid()) + "_" +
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
  // A short evaluate that would write csv() if it ran.
  Outcome evaluate(const std::string& arguments) {
    return run_forage("evaluate " + arguments + " --trials 2 --csv " + csv());
  }
  void expect_refused(const Outcome& outcome, const std::string& must_contain) {
    EXPECT_EQ(outcome.status, 2) << outcome.output;
    EXPECT_NE(outcome.output.find(must_contain), std::string::npos) << "expected: " << must_contain << "\n"
                                                                    << outcome.output;
    EXPECT_FALSE(fs::exists(csv())) << "a refused command must not write its output";
  }
  std::string cpfa_text() const {
    return "algorithm: cpfa\nprobability_of_switching_to_search: 0.5\nprobability_of_returning_to_nest: 0.01\n"
           "uninformed_search_variation: 0.1\nrate_of_informed_search_decay: 0.1\nrate_of_site_fidelity: 1\n"
           "rate_of_laying_pheromone: 1\nrate_of_pheromone_decay: 1\n";
  }
  fs::path directory_;
};

TEST_F(Refusal, DuplicateKeyNamesBothLines) {
  // Before: the first value won (4 robots ran) and the second was never checked.
  const auto scenario = write("scenario.yaml", "robots: 4\nduration: 60\nrobots: 24\n");
  expect_refused(evaluate("CPFA_u -d uniform --scenario " + scenario),
                 scenario + ":3: duplicate key 'robots' (also on line 1)");
  const auto nan = write("nan.yaml", "algorithm: ddsa\nsearcher_gap: 0.18\nsearcher_gap: .nan\n");
  expect_refused(evaluate(nan + " -d uniform"), nan + ":3: duplicate key 'searcher_gap' (also on line 2)");
  const auto strategy = write("twice.yaml", cpfa_text() + "rate_of_site_fidelity: 30\n");
  expect_refused(evaluate(strategy + " -d uniform"), strategy + ":9: duplicate key 'rate_of_site_fidelity' (also on line 6)");
}

TEST_F(Refusal, DirectoryGivenAsAFile) {
  // Before: a directory read as an empty file, so the defaults ran with exit 0.
  const std::string dir = directory_.string();
  expect_refused(evaluate("CPFA_u -d uniform --scenario " + dir), dir + ": not a regular file (a directory)");
  const auto out = (directory_ / "run").string();
  const auto outcome = run_forage("evolve -d uniform --out " + out + " --ga " + dir);
  EXPECT_EQ(outcome.status, 2) << outcome.output;
  EXPECT_NE(outcome.output.find("not a regular file"), std::string::npos) << outcome.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Refusal, FifoAndDeviceAreNotRead) {
  // Before: a FIFO blocked forever and /dev/zero grew to gigabytes.
  const auto fifo = (directory_ / "fifo.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expect_refused(evaluate("CPFA_u -d uniform --scenario " + fifo), fifo + ": not a regular file");
  expect_refused(evaluate("CPFA_u -d uniform --scenario /dev/zero"), "/dev/zero: not a regular file");
  expect_refused(evaluate("/dev/null -d uniform"), "/dev/null: not a regular file");
}

TEST_F(Refusal, OversizedFile) {
  const auto big = (directory_ / "big.yaml").string();
  { std::ofstream(big) << "robots: 24\n"; }
  fs::resize_file(big, 2 << 20);  // a sparse 2 MiB file: no YAML file a person edits is that large
  expect_refused(evaluate("CPFA_u -d uniform --scenario " + big), big + ": the file is larger than");
}

TEST_F(Refusal, StrategyThatNamesItselfIsACycle) {
  // Before: load_strategy recursed until the stack overflowed (SIGSEGV, exit 139).
  const auto self = write("self.yaml", "algorithm: adma\nuniform_strategy: self.yaml\nclustered_strategy: CPFA_c\n");
  const auto outcome = evaluate(self + " -d uniform");
  expect_refused(outcome, self + ":2: 'uniform_strategy' = self.yaml: the strategy files refer to each other in a cycle");
  EXPECT_NE(outcome.output.find(fs::weakly_canonical(self).string() + " -> " + fs::weakly_canonical(self).string()),
            std::string::npos)
      << outcome.output;
}

TEST_F(Refusal, TwoStrategiesNamingEachOtherAreACycle) {
  const auto a = write("a.yaml", "algorithm: adma\nuniform_strategy: b.yaml\nclustered_strategy: b.yaml\n");
  const auto b = write("b.yaml", "algorithm: adma\n\nclustered_strategy: a.yaml\nuniform_strategy: a.yaml\n");
  const auto outcome = evaluate(a + " -d clustered");
  const auto ca = fs::weakly_canonical(a).string(), cb = fs::weakly_canonical(b).string();
  expect_refused(outcome, b + ":4: 'uniform_strategy' = a.yaml: the strategy files refer to each other in a cycle: " +
                              ca + " -> " + cb + " -> " + ca);
  EXPECT_NE(outcome.output.find("(in the file named by 'uniform_strategy' at " + a + ":2)"), std::string::npos)
      << outcome.output;
}

TEST_F(Refusal, MissingKeyNamesTheLineOfItsMapping) {
  const auto strategy = write("short.yaml", "# a CPFA set with one parameter\nname: short\nprobability_of_switching_to_search: 1\n");
  expect_refused(evaluate(strategy + " -d uniform"),
                 strategy + ":2: missing 'probability_of_returning_to_nest' (a number in [0, 1]) in the mapping that starts here");
  write("u.yaml", cpfa_text());
  const auto adma = write("adma.yaml", "\n\nalgorithm: adma\nuniform_strategy: u.yaml\n");
  expect_refused(evaluate(adma + " -d uniform"), adma + ":3: missing 'clustered_strategy'");
}

TEST_F(Refusal, MissingReferencedFileNamesTheReferringFileAndLine) {
  write("u.yaml", cpfa_text());
  const auto adma = write("adma.yaml", "algorithm: adma\nuniform_strategy: u\nclustered_strategy: nowhere.yaml\n");
  expect_refused(evaluate(adma + " -d uniform"), adma + ":3: 'clustered_strategy' = nowhere.yaml: no such file");
  // An error inside the referred file says where it was referred from.
  write("CPFA_bad.yaml", "algorithm: cpfa\nprobability_of_switching_to_search: 2\n");
  const auto bad = write("adma2.yaml", "algorithm: adma\nuniform_strategy: CPFA_bad\nclustered_strategy: CPFA_bad\n");
  const auto outcome = evaluate(bad + " -d uniform");
  expect_refused(outcome, "CPFA_bad.yaml:2: 'probability_of_switching_to_search' must be in [0, 1]");
  EXPECT_NE(outcome.output.find("(in the file named by 'uniform_strategy' at " + bad + ":2)"), std::string::npos)
      << outcome.output;
}

TEST_F(Refusal, SettingsWithoutPhysicalMeaning) {
  // Before: each of these ran and reported 0 resources delivered.
  expect_refused(evaluate("CPFA_u -d uniform --set duration=0"), "duration = 0 s is shorter than one tick");
  expect_refused(evaluate("CPFA_u -d uniform --set duration=0.01"), "shorter than one tick (1 / ticks_per_second = 0.0625 s)");
  expect_refused(evaluate("CPFA_u -d uniform --set resources=0"), "'resources' must be a whole number in [1, 10000000], got 0");
  expect_refused(evaluate("CPFA_u -d uniform --set resource_radius=-0"), "'resource_radius' must be in [0.001, 10], got -0");
  expect_refused(evaluate("CPFA_u -d uniform --set decision_period=0.01"),
                 "decision_period = 0.01 s is shorter than one tick");
  expect_refused(evaluate("CPFA_u -d uniform --set start_rows=0"), "'start_rows' must be a whole number in [1, 100000]");
  const auto tiny = write("tiny.yaml", "duration: 1e-320\n");
  expect_refused(evaluate("CPFA_u -d uniform --scenario " + tiny), tiny + ":1: 'duration' must be a number");
  const auto denormal = write("denormal.yaml", "resource_radius: 4.9e-324\n");
  expect_refused(evaluate("CPFA_u -d uniform --scenario " + denormal), denormal + ":1: 'resource_radius' must be a number");
}

TEST_F(Refusal, MotionSettingsNoRobotCouldFollow) {
  // The default turns 2 x 0.08 / 0.14 / 16 = 0.0714 rad a tick and drives 0.16 / 16 = 0.01 m a tick.
  expect_refused(evaluate("CPFA_u -d uniform --set heading_tolerance=0.02"),
                 "heading_tolerance = 0.02 rad is less than half a tick's turn");
  expect_refused(evaluate("CPFA_u -d uniform --set wheel_base=0.001"), "is less than half a tick's turn");
  expect_refused(evaluate("CPFA_u -d uniform --set heading_tolerance=1.5"),
                 "'heading_tolerance' must be in [0.0001, 1], got 1.5");
  expect_refused(evaluate("CPFA_u -d uniform --set arrival_tolerance=0.01"),
                 "arrival_tolerance = 0.01 m is not more than one drive step (forward_speed / ticks_per_second = "
                 "0.16 / 16 = 0.01 m)");
  expect_refused(evaluate("CPFA_u -d uniform --set forward_speed=1"), "is not more than one drive step");
  expect_refused(evaluate("CPFA_u -d uniform --set rotation_speed=0"), "'rotation_speed' must be in [0.001, 100]");
  // A faster clock makes the same tolerance reachable.
  const auto faster = run_forage("evaluate CPFA_u -d uniform --trials 2 --set duration=5 --set arrival_tolerance=0.01 "
                                 "--set ticks_per_second=32");
  EXPECT_EQ(faster.status, 0) << faster.output;
  // DDSA brings its clock and tolerances: at 16 ticks a second a step is its whole 1 cm tolerance.
  const auto slow = write("slow_ddsa.yaml", "algorithm: ddsa\nticks_per_second: 16\n");
  expect_refused(evaluate(slow + " -d uniform"),
                 slow + " (DDSA's ticks_per_second and tolerances with the scenario's speeds): arrival_tolerance = "
                        "0.01 m is not more than one drive step");
  const auto out = (directory_ / "comparison").string();
  const auto compared = run_forage("compare --out " + out + " --runs 2 --distributions uniform --algorithms CPFA_u," +
                                   slow + " --set duration=5");
  EXPECT_EQ(compared.status, 2) << compared.output;
  EXPECT_NE(compared.output.find("is not more than one drive step"), std::string::npos) << compared.output;
  EXPECT_FALSE(fs::exists(out)) << "a refused comparison must not create its directory";
  const auto turning = write("turning_ddsa.yaml", "algorithm: ddsa\nheading_tolerance: 2\n");
  expect_refused(evaluate(turning + " -d uniform"), turning + ":2: 'heading_tolerance' must be in [0.0001, 1]");
}

TEST_F(Refusal, SeedOutOfRange) {
  // Before: both were taken as 2^64 - 1.
  expect_refused(evaluate("CPFA_u -d uniform --seed 18446744073709551616"), "--seed");
  expect_refused(evaluate("CPFA_u -d uniform --seed -1"), "--seed");
  const auto out = (directory_ / "run").string();
  const auto outcome = run_forage("evolve -d uniform --out " + out + " --seed 18446744073709551616");
  EXPECT_EQ(outcome.status, 2) << outcome.output;
  EXPECT_FALSE(fs::exists(out));
  // The largest seed is a seed.
  const auto largest = run_forage("evaluate CPFA_u -d uniform --trials 2 --set duration=5 --seed 18446744073709551615");
  EXPECT_EQ(largest.status, 0) << largest.output;
  EXPECT_NE(largest.output.find("seed 18446744073709551615"), std::string::npos) << largest.output;
}

TEST_F(Refusal, CheckpointWithGenesOutOfBoundsIsRefusedAtLoad) {
  const auto run = (directory_ / "run").string();
  const auto first = run_forage("evolve -d uniform --out " + run +
                                " --set population=4 --set elites=1 --set generations=1 --set trials=1 --set duration=10 --threads 1");
  ASSERT_EQ(first.status, 0) << first.output;
  const auto checkpoint = (fs::path(run) / "checkpoint.bin").string();
  ga::GaState state = ga::load_checkpoint(checkpoint);
  state.population.genomes(1, 0) = 5.0;  // p_s is a probability
  ga::save_checkpoint(checkpoint, state);  // a correct checksum over a wrong gene
  const auto resumed = run_forage("resume " + run + " --generations 2 --threads 1");
  EXPECT_EQ(resumed.status, 2) << resumed.output;
  EXPECT_NE(resumed.output.find(checkpoint + ": genome 1 of the population has a gene outside its bounds"),
            std::string::npos)
      << resumed.output;
  EXPECT_EQ(ga::load_checkpoint(checkpoint).generation, 1) << "a refused resume must not change the run";
}

TEST_F(Refusal, ResourcesThatCannotBePlacedAreRefusedAtOnce) {
  // Before: 15 s of placement attempts, then exit 1 "the arena is too full".
  const auto start = std::chrono::steady_clock::now();
  expect_refused(evaluate("CPFA_u -d uniform --set resources=100000"),
                 "resources = 100000 cannot be placed by the uniform distribution in arena_size = 30 m");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10);
  expect_refused(evaluate("CPFA_c -d clustered --set resources=60000 --set clusters=1"),
                 "a pile is 36.6 m wide, wider than the 29.6 m the arena leaves");
  // jumble and mystery may draw any basic distribution.
  expect_refused(evaluate("CPFA_u -d mystery --set resources=30000 --set clusters=1"),
                 "by the mystery distribution (which may lay them out clustered)");
  // A start grid that does not fit.
  expect_refused(evaluate("CPFA_u -d uniform --set arena_size=1 --set robots=24"), "the start grid");
}

TEST_F(Refusal, LayoutsRandomPlacementReachesAreNotRefused) {
  // Near the largest counts measured to place for every seed in a 5 m arena
  // (sim/placement.cpp): they run; a little beyond the limits, they are refused.
  for (const char* layout : {"CPFA_u -d uniform --set resources=1380", "CPFA_c -d clustered --set resources=700",
                             "CPFA_p -d powerlaw --set resources=830"}) {
    const auto outcome = run_forage(std::string("evaluate ") + layout + " --set arena_size=5 --set duration=5 --trials 2");
    EXPECT_EQ(outcome.status, 0) << layout << "\n" << outcome.output;
  }
  expect_refused(evaluate("CPFA_u -d uniform --set arena_size=5 --set resources=1600"),
                 "more than the 55% random placement reaches");
  expect_refused(evaluate("CPFA_p -d powerlaw --set arena_size=10 --set resources=8500"),
                 "more than the 150% random placement reaches");
}

TEST_F(Refusal, MemoryBeyondTheLimitIsRefusedWithTheFigure) {
  expect_refused(run_forage_with("FORAGE_MEMORY_LIMIT=64M", "evaluate CPFA_u -d uniform --set resources=2000000 "
                                 "--set arena_size=10000 --threads 1 --trials 2 --csv " + csv()),
                 "the scenario needs about 0.");
  const auto outcome = run_forage_with("FORAGE_MEMORY_LIMIT=64M", "evaluate CPFA_u -d uniform --threads 1 --trials 2 "
                                       "--set resources=2000000 --set arena_size=10000 --csv " + csv());
  EXPECT_NE(outcome.output.find("more than the limit of 0.07 GB (FORAGE_MEMORY_LIMIT"), std::string::npos)
      << outcome.output;
  expect_refused(run_forage_with("FORAGE_MEMORY_LIMIT=lots", "evaluate CPFA_u -d uniform --csv " + csv()),
                 "FORAGE_MEMORY_LIMIT=lots: expected a positive number of bytes");
}

TEST_F(Refusal, ATenKilometreArenaRunsInWellUnderOneGigabyte) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space; the limit below cannot apply";
#endif
  // Before: a dense resource grid of 1.25e9 cells, 4.4 to 4.9 GB resident.
  const auto outcome = run_forage_with(
      "", "bash -c 'ulimit -v 1000000 && exec " + std::string(FORAGE_BINARY) +
              " evaluate CPFA_u -d uniform --set arena_size=10000 --set duration=30 --trials 2 --threads 1'");
  EXPECT_EQ(outcome.status, 0) << outcome.output;
}

TEST(SparseResourceField, QueriesInAHugeArenaMatchBruteForce) {
  // A 10 km arena: a dense grid of 0.283 m cells would be 1.25e9 cells (5 GB).
  sim::ResourceField field;
  const double half = 5000.0, cell = 0.283;
  field.configure(half, cell, 4000);
  EXPECT_LT(sim::ResourceField::bytes_for(half, cell, 4000), 1 << 20);
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> anywhere(-half, half), near(-1.0, 1.0);
  std::vector<std::pair<double, double>> placed;
  // Clumps (many resources a cell, cells sharing buckets) and scattered ones, walls included.
  for (int i = 0; i < 4000; ++i) {
    const double x = i % 2 ? anywhere(random) : std::clamp(3.0 * near(random) + (i % 8) * 1000.0 - half, -half, half);
    const double y = i % 2 ? anywhere(random) : std::clamp(3.0 * near(random) + half - 0.5, -half, half);
    placed.emplace_back(x, y);
    field.add(x, y);
  }
  for (int i = 0; i < 4000; i += 3) field.remove(i);
  for (int q = 0; q < 20000; ++q) {
    const auto& around = placed[static_cast<std::size_t>(q) % placed.size()];
    const double x = std::clamp(around.first + 0.3 * near(random), -half, half);
    const double y = std::clamp(around.second + 0.3 * near(random), -half, half);
    const double radius = cell * std::abs(near(random));
    int lowest = -1, count = 0;
    for (std::size_t i = 0; i < placed.size(); ++i) {
      if (!field.present(static_cast<int>(i))) continue;
      const double dx = placed[i].first - x, dy = placed[i].second - y;
      if (dx * dx + dy * dy > radius * radius) continue;
      ++count;
      if (lowest < 0) lowest = static_cast<int>(i);
    }
    ASSERT_EQ(field.find_within(x, y, radius), lowest) << q;
    ASSERT_EQ(field.count_within(x, y, radius), count) << q;
  }
}

}  // namespace
}  // namespace forage
