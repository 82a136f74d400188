// Issue 14, signals and locks: SIGINT/SIGTERM stop evolve, resume and compare
// within seconds (trials in progress abandoned, what is complete saved, exit
// 130, the resume command printed), a second signal stops at once, a run under
// a scheduler's SIGTERM-then-SIGKILL resumes exactly, `compare --resume`
// finishes to the files of an uninterrupted comparison, and one process at a
// time works in a run directory (a stale lock after kill -9 is taken over).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "core/input_error.hpp"
#include "core/interruption.hpp"
#include "ga/checkpoint.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"
#include "sim/trial.hpp"
#include "tests/support/csv_rows.hpp"
#include "tests/support/forage_process.hpp"

namespace forage {
namespace {

using namespace test_support;

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Ending {
  bool exited = false;
  int status = -1;   // exit status, or the signal that killed it
  double seconds = 0;  // from the call until it ended
};

// What a scheduler does: wait up to `grace` seconds, then SIGKILL.
Ending wait_or_kill(pid_t pid, double grace) {
  const auto start = Clock::now();
  int raw = 0;
  while (::waitpid(pid, &raw, WNOHANG) == 0) {
    if (std::chrono::duration<double>(Clock::now() - start).count() > grace) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &raw, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  Ending ending;
  ending.exited = WIFEXITED(raw);
  ending.status = ending.exited ? WEXITSTATUS(raw) : WTERMSIG(raw);
  ending.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return ending;
}

int saved_generation(const fs::path& dir) {
  try {
    return ga::load_checkpoint((dir / "checkpoint.bin").string()).generation;
  } catch (const InputError&) {
    return -1;
  }
}

bool wait_until(const std::function<bool()>& condition, double seconds = 120) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

std::string history_without_clock(const fs::path& dir) {
  return test_support::history_without_clock(read_whole_file((dir / "history.csv").string()));
}

void expect_same_run(const fs::path& reference, const fs::path& other) {
  EXPECT_EQ(history_without_clock(reference), history_without_clock(other));
  const ga::GaState a = ga::load_checkpoint((reference / "checkpoint.bin").string());
  const ga::GaState b = ga::load_checkpoint((other / "checkpoint.bin").string());
  EXPECT_EQ(a.generation, b.generation);
  EXPECT_EQ(a.population.genomes, b.population.genomes);
  EXPECT_EQ(a.population.trial_scores, b.population.trial_scores);
  EXPECT_EQ(a.random.state(), b.random.state());
  EXPECT_EQ(a.best_genome, b.best_genome);
  EXPECT_EQ(sim::to_vector(std::get<sim::CpfaParameters>(sim::load_strategy((reference / "best.yaml").string()).strategy)),
            sim::to_vector(std::get<sim::CpfaParameters>(sim::load_strategy((other / "best.yaml").string()).strategy)));
}

// A small world; a generation of 48 x 2 ten-minute trials takes about a second.
const std::string kWorld = " --set robots=6 --set resources=200 --set arena_size=10 --threads 2";
const std::string kSteady = kWorld + " --set duration=600 --set population=48 --set trials=2 --seed 5";
// One generation of this would take hours: only abandoning its trials stops it soon.
const std::string kEndless = kWorld + " --set duration=3600 --set population=100000 --set trials=4 --seed 5";

TEST(Signals, SigtermDuringTheFinalRescoringSaysTheGenerationsAreSaved) {
  // Before: after "the last completed generation is saved", forage went on to
  // print "nothing of this command was saved".
  const fs::path dir = scratch("rescoring");
  const fs::path log = scratch("rescoring.log");
  const pid_t pid = spawn("evolve -d uniform --out " + dir.string() + kWorld +
                              " --set duration=600 --set population=8 --set trials=1 --set generations=1 --seed 5"
                              " --set rescore_trials=100000",
                          log);
  ASSERT_TRUE(wait_until([&] { return saved_generation(dir) == 1; })) << read_whole_file(log.string());
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // into the re-scoring
  ::kill(pid, SIGTERM);
  const Ending ending = wait_or_kill(pid, 30);
  ASSERT_TRUE(ending.exited);
  EXPECT_EQ(ending.status, 130);
  const std::string output = read_whole_file(log.string());
  EXPECT_NE(output.find("Continue with: forage resume " + dir.string()), std::string::npos) << output;
  EXPECT_EQ(output.find("of this command was saved"), std::string::npos) << output;
  EXPECT_EQ(saved_generation(dir), 1);
}

TEST(Signals, SigtermAbandonsAnEndlessGenerationWithinSeconds) {
  // Before: the signal was noted and the run went on until the generation ended.
  const fs::path dir = scratch("endless");
  const fs::path log = scratch("endless.log");
  const pid_t pid = spawn("evolve -d uniform --out " + dir.string() + kEndless + " --set generations=2", log);
  ASSERT_TRUE(wait_until([&] { return saved_generation(dir) == 0; }));
  std::this_thread::sleep_for(std::chrono::seconds(1));  // well into generation 1
  ::kill(pid, SIGTERM);
  const Ending ending = wait_or_kill(pid, 30);
  ASSERT_TRUE(ending.exited) << "still running 30 s after SIGTERM; a scheduler would have killed it";
  EXPECT_EQ(ending.status, 130);
  EXPECT_LT(ending.seconds, 10);
  const std::string output = read_whole_file(log.string());
  EXPECT_NE(output.find("Continue with: forage resume " + dir.string()), std::string::npos) << output;
  EXPECT_EQ(saved_generation(dir), 0) << "the checkpoint before the abandoned generation stays";
}

TEST(Signals, SecondSignalStopsAtOnce) {
  const fs::path dir = scratch("twice");
  const fs::path log = scratch("twice.log");
  const pid_t pid = spawn("evolve -d uniform --out " + dir.string() + kEndless + " --set generations=2", log);
  ASSERT_TRUE(wait_until([&] { return saved_generation(dir) == 0; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ::kill(pid, SIGINT);
  ::kill(pid, SIGTERM);  // a second SIGINT sent this fast could merge with the first
  const Ending ending = wait_or_kill(pid, 30);
  ASSERT_TRUE(ending.exited);
  EXPECT_EQ(ending.status, 130);
  EXPECT_LT(ending.seconds, 5);
  const std::string output = read_whole_file(log.string());
  EXPECT_NE(output.find("stopped at once"), std::string::npos) << output;
  EXPECT_EQ(saved_generation(dir), 0);
}

TEST(Signals, SigtermRepeatedWithinASecondIsOneStop) {
  // Slurm's stop can reach a task twice, from the job step and forwarded by
  // srun a moment later: the same request, so it must not stop at once (a
  // second request would _exit this test process with status 130).
  install_interrupt_handlers();
  ::raise(SIGTERM);
  ::raise(SIGTERM);
  EXPECT_TRUE(interrupt_requested());
  EXPECT_EQ(interrupt_signal(), SIGTERM);
  clear_interrupt();
  EXPECT_FALSE(interrupt_requested());
}

TEST(Signals, SchedulerSigtermThenSigkillKeepsEveryFinishedGenerationAndResumesExactly) {
  const std::string settings = kSteady + " --set generations=6";
  const fs::path straight = scratch("straight");
  ASSERT_EQ(forage("evolve -d uniform --out " + straight.string() + settings).status, 0);

  const fs::path dir = scratch("scheduled");
  const fs::path log = scratch("scheduled.log");
  const pid_t pid = spawn("evolve -d uniform --out " + dir.string() + settings, log);
  ASSERT_TRUE(wait_until([&] { return saved_generation(dir) >= 2; }));
  const int finished_before_signal = saved_generation(dir);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // into the next generation
  ::kill(pid, SIGTERM);
  const Ending ending = wait_or_kill(pid, 30);  // Slurm's default KillWait
  ASSERT_TRUE(ending.exited) << "needed the SIGKILL";
  if (ending.status == 0) GTEST_SKIP() << "the run finished before the signal (machine too fast for this test)";
  EXPECT_EQ(ending.status, 130);
  const int saved = saved_generation(dir);
  EXPECT_GE(saved, finished_before_signal) << "a finished generation was lost";
  EXPECT_LT(saved, 6);
  const std::string history = history_without_clock(dir);
  EXPECT_EQ(std::count(history.begin(), history.end(), '\n'), saved + 1);  // the header and a row a generation

  const Result resumed = forage("resume " + dir.string());
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  expect_same_run(straight, dir);
}

TEST(Signals, ATrialInProgressNoticesASignalOnItsOwnClock) {
  // One trial of a 10^7 s scenario in a 200 m arena runs for minutes of wall
  // time; the signal must end it within about a second, for CPFA on the
  // scenario's clock and for DDSA on its own (32 ticks a second).
  install_interrupt_handlers();
  sim::Scenario scenario = sim::default_scenario();
  scenario.duration = 1.0e7;
  scenario.arena_size = 200;
  const std::string params = FORAGE_SOURCE_DIR "/params/";
  for (const char* name : {"CPFA_u.yaml", "ddsa.yaml"}) {
    const sim::Strategy strategy = sim::load_strategy(params + name).strategy;
    std::thread signaller([] {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      ::kill(::getpid(), SIGTERM);
    });
    const auto start = Clock::now();
    EXPECT_THROW(sim::run_trial(scenario, strategy, sim::Distribution::uniform, 3), Interrupted) << name;
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    signaller.join();
    EXPECT_LT(seconds, 10) << name;
    EXPECT_EQ(interrupt_signal(), SIGTERM) << name;
    clear_interrupt();
    EXPECT_FALSE(interrupt_requested());
  }
}

// -------------------------------------------------------------- compare

const std::string kCompare =
    " --runs 12 --distributions uniform,clustered --algorithms CPFA_u,DDSA --set duration=600" + kWorld;

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(Signals, InterruptedCompareResumesToTheFilesOfAnUninterruptedOne) {
  // Before: compare had no handler: killed with no message, and a rerun needed --force.
  const fs::path dir = scratch("compare");
  const fs::path log = scratch("compare.log");
  const pid_t pid = spawn("compare --out " + dir.string() + kCompare, log);
  ASSERT_TRUE(wait_until([&] { return fs::exists(dir / "finished_trials.csv"); }));
  ::kill(pid, SIGTERM);
  const Ending ending = wait_or_kill(pid, 30);
  ASSERT_TRUE(ending.exited);
  if (ending.status == 0) GTEST_SKIP() << "the comparison finished before the signal";
  EXPECT_EQ(ending.status, 130);
  EXPECT_LT(ending.seconds, 10);
  const std::string output = read_whole_file(log.string());
  EXPECT_NE(output.find("Continue with: forage compare --resume " + dir.string()), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(dir / "report.md"));
  const std::string saved = read_whole_file((dir / "finished_trials.csv").string());
  EXPECT_GT(std::count(saved.begin(), saved.end(), '\n'), 1) << "no finished trial was saved";

  const Result again = forage("compare --out " + dir.string() + kCompare);
  EXPECT_EQ(again.status, 2) << again.output;
  EXPECT_NE(again.output.find("forage compare --resume"), std::string::npos) << again.output;

  const Result resumed = forage("compare --resume " + dir.string() + " --threads 1");
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  const fs::path interrupted = scratch("compare_interrupted");
  fs::rename(dir, interrupted);

  // The same comparison uninterrupted, at the same path (the path is in the record).
  ASSERT_EQ(forage("compare --out " + dir.string() + kCompare).status, 0);
  EXPECT_EQ(listing(interrupted), listing(dir));
  for (const char* name :
       {"runs.csv", "deliveries_by_minute.csv", "summary.json", "report.md", "scenario.yaml", "boxplot_uniform.svg"})
    EXPECT_EQ(read_whole_file((interrupted / name).string()), read_whole_file((dir / name).string())) << name;
}

TEST(Signals, ResumeRefusesWhatIsNotAnUnfinishedComparison) {
  const fs::path dir = scratch("not_a_comparison");
  fs::create_directories(dir);
  const Result result = forage("compare --resume " + dir.string());
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("no unfinished comparison"), std::string::npos) << result.output;
  const Result mixed = forage("compare --resume " + dir.string() + " --runs 5");
  EXPECT_EQ(mixed.status, 2) << mixed.output;
}

// -------------------------------------------------------------- locks

TEST(Locks, ASecondProcessIsRefusedNamingTheHolderAndAStaleLockIsTakenOver) {
  // Before: every one of these exited 0 and the first run's results were overwritten.
  const fs::path dir = scratch("locked");
  const fs::path log = scratch("locked.log");
  const pid_t pid = spawn("evolve -d uniform --out " + dir.string() + kEndless + " --set generations=2", log);
  ASSERT_TRUE(wait_until([&] { return saved_generation(dir) == 0; }));
  const std::string holder = "pid " + std::to_string(pid) + " on host ";
  for (const std::string& other :
       {"resume " + dir.string(), "evolve -d uniform --out " + dir.string() + kEndless + " --resume",
        "evolve -d uniform --out " + dir.string() + kWorld + " --set duration=3600 --force --seed 8",
        "compare --out " + dir.string() + " --force" + kCompare}) {
    const Result refused = forage(other);
    EXPECT_EQ(refused.status, 2) << other << "\n" << refused.output;
    EXPECT_NE(refused.output.find("in use by another forage process (" + holder), std::string::npos)
        << other << "\n" << refused.output;
  }
  const std::string checkpoint = read_whole_file((dir / "checkpoint.bin").string());

  ::kill(pid, SIGKILL);  // leaves its lock file behind, naming it
  wait_or_kill(pid, 10);
  EXPECT_NE(read_whole_file((dir / ".forage.lock").string()).find(holder), std::string::npos);
  EXPECT_EQ(read_whole_file((dir / "checkpoint.bin").string()), checkpoint) << "a refused process wrote";
  const Result resumed = forage("evolve -d uniform --out " + dir.string() + kSteady + " --set generations=1 --force");
  EXPECT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("took over the lock of " + holder), std::string::npos) << resumed.output;
  EXPECT_EQ(read_whole_file((dir / ".forage.lock").string()), "") << "a finished run releases its lock";
}

}  // namespace
}  // namespace forage
