// End to end through the forage binary: evolve, resume (after a stop, a
// SIGKILL, a SIGINT), export, the NLopt baselines, refine, and every refusal
// (corrupted checkpoint, changed config, non-empty output directory) with exit
// status 2 and nothing overwritten.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "core/build_info.hpp"
#include "core/input_error.hpp"
#include "evaluators/cpfa_problem.hpp"
#include "ga/checkpoint.hpp"
#include "sim/strategy.hpp"
#include "tests/support/csv_rows.hpp"
#include "tests/support/forage_process.hpp"

namespace forage {
namespace {

using namespace test_support;

namespace fs = std::filesystem;

// The reduced scenario and a small GA: a generation takes a few tens of ms.
const std::string kSettings =
    " --set duration=120 --set robots=6 --set resources=200 --set arena_size=10"
    " --set population=8 --set trials=2 --seed 11 --threads 2";

// Waits until `dir`'s checkpoint holds at least `generation` generations.
bool wait_for_generation(const fs::path& dir, int generation, double seconds = 60) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    try {
      if (ga::load_checkpoint((dir / "checkpoint.bin").string()).generation >= generation) return true;
    } catch (const InputError&) {  // not there yet
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

std::string history_without_clock(const fs::path& dir) {
  return test_support::history_without_clock(read_whole_file((dir / "history.csv").string()));
}

sim::CpfaParameters best_parameters(const fs::path& dir) {
  return std::get<sim::CpfaParameters>(sim::load_strategy((dir / "best.yaml").string()).strategy);
}

void expect_same_parameters(const sim::CpfaParameters& a, const sim::CpfaParameters& b) {
  EXPECT_EQ(sim::to_vector(a), sim::to_vector(b));
}

// Same final population and best as `reference` (checkpoints compared field by field).
void expect_same_run(const fs::path& reference, const fs::path& other) {
  EXPECT_EQ(history_without_clock(reference), history_without_clock(other));
  expect_same_parameters(best_parameters(reference), best_parameters(other));
  const ga::GaState a = ga::load_checkpoint((reference / "checkpoint.bin").string());
  const ga::GaState b = ga::load_checkpoint((other / "checkpoint.bin").string());
  EXPECT_EQ(a.generation, b.generation);
  EXPECT_EQ(a.population.genomes, b.population.genomes);
  EXPECT_EQ(a.population.trial_scores, b.population.trial_scores);
  EXPECT_EQ(a.random.state(), b.random.state());
  EXPECT_EQ(a.best_genome, b.best_genome);
}

// A finished 6-generation run, made once and copied by the tests that need one.
const fs::path& reference_run() {
  static const fs::path dir = [] {
    const fs::path path = scratch("reference6");
    const Result result = forage("evolve -d uniform --out " + path.string() + kSettings + " --set generations=6");
    EXPECT_EQ(result.status, 0) << result.output;
    return path;
  }();
  return dir;
}

fs::path copy_of_reference(const std::string& name) {
  const fs::path path = scratch(name);
  fs::copy(reference_run(), path, fs::copy_options::recursive);
  return path;
}

std::string files_snapshot(const fs::path& dir) {
  std::string snapshot;
  for (const auto& name : {"checkpoint.bin", "history.csv", "best.yaml", "config.yaml", "fitness.png"})
    snapshot += fs::exists(dir / name) ? read_whole_file((dir / name).string()) : std::string("(missing)");
  return snapshot;
}

TEST(EvolveCli, WritesEveryOutputAndPrintsTheBestGenome) {
  const fs::path& dir = reference_run();
  for (const auto& name : {"checkpoint.bin", "history.csv", "best.yaml", "config.yaml", "fitness.png"})
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  EXPECT_EQ(ga::load_checkpoint((dir / "checkpoint.bin").string()).generation, 6);
  const sim::StrategyFile best = sim::load_strategy((dir / "best.yaml").string());
  ASSERT_TRUE(best.provenance);
  EXPECT_EQ(best.provenance->distribution, "uniform");
  EXPECT_EQ(best.provenance->seed, "11");
  // forage evaluate takes best.yaml as it is.
  const Result evaluated = forage("evaluate " + (dir / "best.yaml").string() +
                                  " -d uniform -n 2 --set duration=60 --set robots=6 --set arena_size=10 "
                                  "--set resources=200");
  EXPECT_EQ(evaluated.status, 0) << evaluated.output;
}

TEST(EvolveCli, ThreeThenResumeToSixEqualsSixStraight) {
  const fs::path dir = scratch("three_then_six");
  Result result = forage("evolve -d uniform --out " + dir.string() + kSettings + " --set generations=3");
  ASSERT_EQ(result.status, 0) << result.output;
  result = forage("resume " + dir.string() + " --generations 6 --threads 1");
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("Fitness plot:"), std::string::npos);
  expect_same_run(reference_run(), dir);
}

// The GA with adaptive trials and uh-cmaes through the command line: 2
// generations then a resume to 4 (on another thread count) equal 4 straight;
// the history has its simulated hours (adaptive trials: 8 x 1 + 4 x 1 trials
// of 120 s a generation = 0.4 h).
TEST(EvolveCli, AdaptiveTrialsAndUhCmaesResumeToTheUninterruptedResult) {
  for (const std::string variant : {" --set adaptive_trials=1", " --optimizer uh-cmaes"}) {
    const fs::path straight = scratch("straight" + std::to_string(variant.size()));
    const fs::path resumed = scratch("resumed" + std::to_string(variant.size()));
    Result result = forage("evolve -d uniform --out " + straight.string() + kSettings + variant + " --set generations=4");
    ASSERT_EQ(result.status, 0) << variant << "\n" << result.output;
    ASSERT_EQ(forage("evolve -d uniform --out " + resumed.string() + kSettings + variant + " --set generations=2").status, 0);
    result = forage("resume " + resumed.string() + " --generations 4 --threads 1");
    ASSERT_EQ(result.status, 0) << variant << "\n" << result.output;
    EXPECT_EQ(history_without_clock(straight), history_without_clock(resumed)) << variant;
    expect_same_parameters(best_parameters(straight), best_parameters(resumed));
    const std::string history = read_whole_file((straight / "history.csv").string());
    EXPECT_NE(history.find(",generation_simulated_hours,simulated_hours,"), std::string::npos) << history;
    if (variant.find("adaptive") != std::string::npos) {
      EXPECT_NE(history.find(",0.4,1.6,"), std::string::npos) << history;  // generation 4: 48 trials so far
    }
  }
}

TEST(EvolveCli, EvolveResumeFlagContinuesARun) {
  const fs::path dir = scratch("evolve_resume");
  ASSERT_EQ(forage("evolve -d uniform --out " + dir.string() + kSettings + " --set generations=6").status, 0);
  // Run again with --resume and the same configuration: nothing left to do, same result.
  const Result result = forage("evolve -d uniform --out " + dir.string() + kSettings + " --set generations=6 --resume");
  EXPECT_EQ(result.status, 0) << result.output;
  expect_same_run(reference_run(), dir);
}

TEST(EvolveCli, SigkillMidRunResumesToTheUninterruptedResult) {
  const std::string settings = kSettings + " --set generations=30";
  const fs::path straight = scratch("kill_straight");
  ASSERT_EQ(forage("evolve -d uniform --out " + straight.string() + settings).status, 0);

  const fs::path killed = scratch("kill_killed");
  const pid_t pid = spawn("evolve -d uniform --out " + killed.string() + settings, scratch("kill.log"));
  ASSERT_TRUE(wait_for_generation(killed, 2));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed";
  const int saved = ga::load_checkpoint((killed / "checkpoint.bin").string()).generation;
  EXPECT_GE(saved, 2);
  EXPECT_LT(saved, 30);
  const Result resumed = forage("resume " + killed.string());
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  expect_same_run(straight, killed);
}

TEST(EvolveCli, SigintSavesExitsWith130AndSaysHowToResume) {
  const fs::path dir = scratch("sigint");
  const fs::path log = scratch("sigint.log");
  const pid_t pid = spawn("evolve -d uniform --out " + dir.string() + kSettings + " --set generations=100000", log);
  ASSERT_TRUE(wait_for_generation(dir, 1));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::string output = read_whole_file(log.string());
  EXPECT_NE(output.find("forage resume " + dir.string()), std::string::npos) << output;
  const ga::GaState state = ga::load_checkpoint((dir / "checkpoint.bin").string());
  EXPECT_GE(state.generation, 1);
  // The history on disk is the checkpoint's: header plus one row per generation
  // (after the '#' provenance lines); an interrupted run is not re-scored.
  std::istringstream history(read_whole_file((dir / "history.csv").string()));
  int rows = 0;
  for (std::string line; std::getline(history, line);) rows += line.rfind('#', 0) != 0;
  EXPECT_EQ(rows, state.generation + 1);
  EXPECT_FALSE(fs::exists(dir / "rescored.csv"));
}

// Waits until the log holds `text`.
bool wait_for_text(const fs::path& log, const std::string& text, double seconds = 60) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    if (fs::exists(log) && read_whole_file(log.string()).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

// Waits until generation 2 and all its files (fitness.png comes last) are
// written, so that a signal sent now lands in generation 3, not while a
// generation's files are written (a signal then stops the run at once).
bool wait_inside_generation(const fs::path& dir) {
  if (!wait_for_generation(dir, 2)) return false;
  const auto written = [&] {
    std::error_code error;
    const auto plot = fs::last_write_time(dir / "fitness.png", error);
    return !error && plot >= fs::last_write_time(dir / "checkpoint.bin", error) && !error;
  };
  for (int tries = 0; tries < 30000 && !written(); ++tries) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return written();
}

// A scheduler's warning (Slurm's --signal=USR1@S, S seconds before the time
// limit): the generation in progress is finished and saved, even when the
// warning comes twice, and the run stops after it.
TEST(EvolveCli, WarningSignalsFinishTheGenerationInProgressEvenWhenRepeated) {
  for (const int signal_number : {SIGUSR1, SIGUSR2}) {
    const std::string name = signal_number == SIGUSR1 ? "SIGUSR1" : "SIGUSR2";
    const fs::path dir = scratch("signal_" + name);
    const fs::path log = scratch("signal_" + name + ".log");
    // Generations of about half a second, so that the signals land inside
    // one (after the previous one's files are written).
    // (kSettings' world with longer trials and a larger population: a setting is given once.)
    const pid_t pid = spawn("evolve -d uniform --out " + dir.string() +
                                " --set robots=6 --set resources=200 --set arena_size=10 --set trials=2 --seed 11"
                                " --threads 2 --set generations=100000 --set duration=1200 --set population=16",
                            log);
    ASSERT_TRUE(wait_inside_generation(dir)) << name;
    const int before = ga::load_checkpoint((dir / "checkpoint.bin").string()).generation;
    ::kill(pid, signal_number);
    // The repeat once the first has been taken (two pending signals are one).
    ASSERT_TRUE(wait_for_text(log, "forage: " + name + " received")) << name;
    ::kill(pid, signal_number);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << name << " killed the process";
    EXPECT_EQ(WEXITSTATUS(status), 130) << name;
    const std::string output = read_whole_file(log.string());
    EXPECT_EQ(output.find("stopped at once"), std::string::npos) << output;
    EXPECT_NE(output.find("forage resume " + dir.string()), std::string::npos) << output;
    const ga::GaState state = ga::load_checkpoint((dir / "checkpoint.bin").string());
    EXPECT_GT(state.generation, before) << name << ": the generation in progress was not saved";
    EXPECT_LT(state.generation, 100000) << name << ": the run did not stop";
  }
}

TEST(EvolveCli, CorruptedCheckpointIsRefusedAndNothingIsOverwritten) {
  const fs::path dir = copy_of_reference("corrupt");
  std::string bytes = read_whole_file((dir / "checkpoint.bin").string());
  bytes[bytes.size() / 2] ^= 0x40;
  write_file_atomically((dir / "checkpoint.bin").string(), bytes);
  const std::string before = files_snapshot(dir);
  const Result result = forage("resume " + dir.string() + " --generations 8");
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("corrupted checkpoint"), std::string::npos) << result.output;
  EXPECT_EQ(files_snapshot(dir), before);

  // A truncated one too (a write cut short).
  write_file_atomically((dir / "checkpoint.bin").string(), bytes.substr(0, bytes.size() / 3));
  const Result truncated = forage("resume " + dir.string());
  EXPECT_EQ(truncated.status, 2);
  EXPECT_NE(truncated.output.find("truncated checkpoint"), std::string::npos) << truncated.output;
}

TEST(EvolveCli, ChangedConfigIsRefusedNamingTheKey) {
  const fs::path dir = copy_of_reference("changed_config");
  // A person edits config.yaml.
  std::string config = read_whole_file((dir / "config.yaml").string());
  const auto at = config.find("\nrobots: 6\n");
  ASSERT_NE(at, std::string::npos);
  config.replace(at, 11, "\nrobots: 7\n");
  write_file_atomically((dir / "config.yaml").string(), config);
  const std::string before = files_snapshot(dir);
  Result result = forage("resume " + dir.string() + " --generations 8");
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("robots: 6 -> 7"), std::string::npos) << result.output;
  EXPECT_EQ(files_snapshot(dir), before);

  // evolve --resume with a different --set.
  result = forage("evolve -d uniform --out " + dir.string() + kSettings +
                  " --set generations=6 --set mutation_rate=0.45 --resume");
  EXPECT_EQ(result.status, 2) << result.output;
  const std::string changed = fmt::format("mutation_rate: {} -> 0.45", ga::GaSettings().mutation_rate);
  EXPECT_NE(result.output.find(changed), std::string::npos) << result.output;
  EXPECT_EQ(files_snapshot(dir), before);

  // --force accepts the edit and carries on.
  result = forage("resume " + dir.string() + " --generations 7 --force");
  EXPECT_EQ(result.status, 0) << result.output;
  EXPECT_EQ(ga::load_checkpoint((dir / "checkpoint.bin").string()).generation, 7);
}

TEST(EvolveCli, ExistingOutputDirectoryIsRefused) {
  const fs::path dir = copy_of_reference("existing");
  const std::string before = files_snapshot(dir);
  Result result = forage("evolve -d uniform --out " + dir.string() + kSettings + " --set generations=2");
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("not empty"), std::string::npos) << result.output;
  EXPECT_EQ(files_snapshot(dir), before);

  const fs::path other = scratch("existing_other");
  fs::create_directories(other);
  write_file_atomically((other / "notes.txt").string(), "mine");
  result = forage("evolve -d uniform --out " + other.string() + kSettings + " --set generations=2");
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_FALSE(fs::exists(other / "checkpoint.bin"));
  EXPECT_EQ(read_whole_file((other / "notes.txt").string()), "mine");

  // --force starts over (and leaves unrelated files alone).
  result = forage("evolve -d uniform --out " + other.string() + kSettings + " --set generations=2 --force");
  EXPECT_EQ(result.status, 0) << result.output;
  EXPECT_EQ(ga::load_checkpoint((other / "checkpoint.bin").string()).generation, 2);
  EXPECT_TRUE(fs::exists(other / "notes.txt"));
}

TEST(EvolveCli, UnknownSetIsRefusedBeforeAnythingIsWritten) {
  const fs::path dir = scratch("unknown_set");
  const Result result = forage("evolve -d uniform --out " + dir.string() + kSettings + " --set populaton=9");
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output.find("did you mean 'population'"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(dir));
}

TEST(EvolveCli, ExportWritesAStrategyThatReadsBackExactly) {
  const fs::path& dir = reference_run();
  const fs::path to = scratch("export") / "CPFA_test.yaml";
  fs::create_directories(to.parent_path());
  Result result = forage("export " + dir.string() + " --name CPFA_test --to " + to.string());
  ASSERT_EQ(result.status, 0) << result.output;
  const sim::StrategyFile file = sim::load_strategy(to.string());
  EXPECT_EQ(file.name, "CPFA_test");
  EXPECT_EQ(file.evolved_for, "uniform");
  // The export is the run's re-scored choice (re-scoring is deterministic,
  // so export's own re-scoring chooses what the run wrote into best.yaml).
  const sim::StrategyFile best = sim::load_strategy((dir / "best.yaml").string());
  expect_same_parameters(std::get<sim::CpfaParameters>(file.strategy), best_parameters(dir));
  ASSERT_TRUE(file.provenance);
  ASSERT_TRUE(best.provenance);
  EXPECT_EQ(file.provenance->generation, best.provenance->generation);
  EXPECT_EQ(file.provenance->seed, "11");
  EXPECT_NE(file.provenance->scenario.find("robots=6"), std::string::npos);
  EXPECT_EQ(file.provenance->fitness, best.provenance->fitness);
  // Issue 33, cut 9: best.yaml and the exported file say which forage made them; the export, the command.
  const std::string made_by = fmt::format("# forage {} commit {}\n", forage_version(), forage_commit());
  EXPECT_EQ(read_whole_file((dir / "best.yaml").string()).rfind(made_by + "# CPFA strategy", 0), 0u);
  const std::string exported = read_whole_file(to.string());
  EXPECT_EQ(exported.rfind(made_by + "# command: ", 0), 0u) << exported;
  EXPECT_NE(exported.find(" export " + dir.string() + " --name CPFA_test --to "), std::string::npos) << exported;
  EXPECT_EQ(file.provenance->rescored_mean, best.provenance->rescored_mean);
  EXPECT_FALSE(file.provenance->rescored_mean.empty());
  // The chosen genome is the rescored.csv row with the highest re-scored mean.
  const ga::GaState state = ga::load_checkpoint((dir / "checkpoint.bin").string());
  EXPECT_GE(std::stoi(file.provenance->generation), 1);
  EXPECT_LE(std::stoi(file.provenance->generation), state.generation);

  // Refuses to overwrite without --force.
  write_file_atomically(to.string(), "precious\n");
  result = forage("export " + dir.string() + " --name CPFA_test --to " + to.string());
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_EQ(read_whole_file(to.string()), "precious\n");
  result = forage("export " + dir.string() + " --name CPFA_test --to " + to.string() + " --force");
  EXPECT_EQ(result.status, 0) << result.output;
  EXPECT_NO_THROW(sim::load_strategy(to.string()));
}

// Issue 33, cut 4: a re-scored mean's interval was the t-interval, which went
// negative for a candidate that rarely delivers ("0.40 [-0.28, 1.08]"); it is
// the bootstrap percentile interval, as evaluate's and compare's are.
TEST(EvolveCli, ReScoredIntervalsAreTheBootstrapsAndNeverGoNegative) {
  const fs::path dir = scratch("rescored_intervals");
  const Result result = forage("evolve -d uniform --out " + dir.string() +
                               " --set duration=300 --set robots=3 --set population=4 --set elites=1 --set generations=1"
                               " --set trials=1 --set rescore_trials=6 --set rescore_finalists=4 --seed 3 --threads 2");
  ASSERT_EQ(result.status, 0) << result.output;
  const auto rows = csv_rows(read_whole_file((dir / "rescored.csv").string()));
  ASSERT_GE(rows.size(), 3u);
  ASSERT_EQ(rows[0][4], "rescored_mean");
  ASSERT_EQ(rows[0][6], "rescored_ci95_low");
  bool t_interval_would_go_negative = false;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const double mean = std::stod(rows[r][4]), sd = std::stod(rows[r][5]), low = std::stod(rows[r][6]),
                 high = std::stod(rows[r][7]);
    EXPECT_GE(low, 0.0) << "candidate " << rows[r][0];
    EXPECT_LE(low, mean) << "candidate " << rows[r][0];
    EXPECT_GE(high, mean) << "candidate " << rows[r][0];
    // t(0.975, 5) = 2.571: where mean - t sd / sqrt(6) < 0 the old interval went below zero.
    if (mean - 2.571 * sd / std::sqrt(6.0) < 0.0) t_interval_would_go_negative = true;
  }
  EXPECT_TRUE(t_interval_would_go_negative) << "no candidate tests the interval: change the scenario";
}

TEST(EvolveCli, ExportReadsTheRecordedRescoringAndWritesWhatReScoringWould) {
  const fs::path dir = copy_of_reference("export_recorded");
  const fs::path to = scratch("export_recorded_library") / "CPFA_x.yaml";
  fs::create_directories(to.parent_path());
  const std::string command = "export " + dir.string() + " --name CPFA_x --to " + to.string() + " --force";
  const std::string record = read_whole_file((dir / "rescored.csv").string());
  ::setenv("FORAGE_PROGRESS_SECONDS", "0", 1);  // a re-scoring shows its bar
  const Result recorded = forage(command);
  ASSERT_EQ(recorded.status, 0) << recorded.output;
  EXPECT_EQ(recorded.output.find("re-scoring candidates"), std::string::npos)
      << "re-scored what the run recorded:\n" << recorded.output;
  const std::string from_record = read_whole_file(to.string());
  // No record (an interrupted run's, or one resumed since): re-scored, the same file.
  fs::remove(dir / "rescored.csv");
  Result rescored = forage(command);
  ASSERT_EQ(rescored.status, 0) << rescored.output;
  EXPECT_NE(rescored.output.find("re-scoring candidates"), std::string::npos) << rescored.output;
  EXPECT_EQ(read_whole_file(to.string()), from_record);
  // A record that is not this run's (another re-scoring seed) is not trusted.
  const std::size_t row = record.find("\n1,") + 1;
  const std::size_t seed_field = [&] {
    std::size_t at = row;
    for (int comma = 0; comma < 9; ++comma) at = record.find(',', at) + 1;
    return at;
  }();
  write_file_atomically((dir / "rescored.csv").string(), record.substr(0, seed_field) + "7" + record.substr(seed_field));
  rescored = forage(command);
  ::unsetenv("FORAGE_PROGRESS_SECONDS");
  ASSERT_EQ(rescored.status, 0) << rescored.output;
  EXPECT_NE(rescored.output.find("re-scoring candidates"), std::string::npos) << rescored.output;
  EXPECT_EQ(read_whole_file(to.string()), from_record);
}

TEST(EvolveCli, NloptBaselinesRunAtTheGaBudgetAndAreNotResumable) {
  for (const std::string name : {"GN_ESCH", "GN_CRS2_LM", "GN_ISRES"}) {
    const fs::path dir = scratch("nlopt_" + name);
    const Result result =
        forage("evolve -d uniform --out " + dir.string() + kSettings + " --set generations=3 --optimizer nlopt:" + name);
    ASSERT_EQ(result.status, 0) << result.output;
    const ga::GaState state = ga::load_checkpoint((dir / "checkpoint.bin").string());
    EXPECT_EQ(state.generation, 3) << name;
    EXPECT_EQ(state.evaluations, 3 * 8 * 2) << name;  // generations x population x trials
    EXPECT_NO_THROW(sim::load_strategy((dir / "best.yaml").string()));
    const Result resumed = forage("resume " + dir.string() + " --generations 4");
    EXPECT_EQ(resumed.status, 2);
    EXPECT_NE(resumed.output.find("cannot be resumed"), std::string::npos) << resumed.output;
  }
  const Result unknown = forage("evolve -d uniform --out " + scratch("nlopt_bad").string() + " --optimizer nlopt:GN_FOO");
  EXPECT_EQ(unknown.status, 2);
}

TEST(EvolveCli, RefineReportsOnFreshSeeds) {
  const fs::path out = scratch("refine") / "refined.yaml";
  fs::create_directories(out.parent_path());
  const Result result = forage(
      "refine CPFA_u -d uniform --budget 15 --trials 2 --report-trials 6 --threads 2 --set duration=120 "
      "--set robots=6 --set resources=200 --set arena_size=10 --out " + out.string());
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("fresh seeds"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("two-tailed p"), std::string::npos) << result.output;
  const sim::StrategyFile file = sim::load_strategy(out.string());
  EXPECT_TRUE(std::holds_alternative<sim::CpfaParameters>(file.strategy));
  const Result again = forage("refine CPFA_u -d uniform --budget 15 --out " + out.string());
  EXPECT_EQ(again.status, 2) << again.output;  // exists, no --force
  EXPECT_NE(again.output.find("the file exists"), std::string::npos) << again.output;
  // Issue 33, cut 9: the provenance names the options as they are spelled.
  const std::string written = read_whole_file(out.string());
  EXPECT_NE(written.find("--optimizer nlopt:LN_BOBYQA --budget 15"), std::string::npos) << written;
  EXPECT_EQ(written.find("--algorithm"), std::string::npos) << written;
  // Issue 33, cut 9: a refined file says which forage made it, and the command.
  EXPECT_EQ(written.rfind(fmt::format("# forage {} commit {}\n# command: ", forage_version(), forage_commit()), 0), 0u)
      << written;
  EXPECT_NE(written.find("refine CPFA_u -d uniform --budget 15 --trials 2"), std::string::npos) << written;
}

// Issue 33, cut 9: a budget under BOBYQA's 2n + 1 start points changed nothing
// without a word; it is refused before any trial, naming the minimum.
TEST(EvolveCli, RefineRefusesABudgetBobyqaCannotTakeAStepWith) {
  const Result result = forage("refine CPFA_u -d uniform --budget 12 --set duration=60");
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("--budget 12: BOBYQA needs at least 15"), std::string::npos) << result.output;
  const Result sbplx = forage("refine CPFA_u -d uniform --budget 3 --trials 1 --report-trials 2 --threads 2"
                              " --set duration=60 --optimizer nlopt:LN_SBPLX");
  EXPECT_EQ(sbplx.status, 0) << sbplx.output;
}

}  // namespace
}  // namespace forage
