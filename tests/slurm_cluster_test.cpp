// forage under a real Slurm: the job scripts shipped in tools/cluster/ are
// submitted as they are, to the cluster named by SLURM_CONF (in CI the
// one-machine cluster of tools/cluster/local_slurm.sh), and must give what an
// uninterrupted OpenMP run gives:
//   - an evolution under `srun --mpi=pmix` with 2 ranks, also when an
//     earlier cluster left its PMIx step directories behind in /tmp;
//   - a job cancelled with scancel mid-generation, continued by a follow-up job
//     (--dependency=afterany);
//   - a job that hits its --time limit without a warning signal: forage stops
//     by itself within KillWait, and a follow-up job continues it;
//   - a job with `--signal=USR1@50`: forage stops before the time limit;
//   - a requeued job (scontrol requeue) continues from its checkpoint;
//   - a rank lost (kill -9, as on a failed node) ends the job, and a follow-up
//     job continues the run;
//   - `forage compare` as a job, cancelled and submitted again;
//   - `forage reproduce` as a job array (tools/cluster/reproduce.sh): the
//     five evolutions as array tasks, the rest as a dependent job.
//
// Skipped, with the reason, when no cluster answers or forage was built
// without MPI; FORAGE_REQUIRE_SLURM=1 (set by .ci/run) turns the skip into a
// failure, so CI cannot pass them silently. The tests of this file take the
// cluster's node for themselves (CTest RESOURCE_LOCK), one after another.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/input_error.hpp"
#include "ga/checkpoint.hpp"
#include "tests/support/csv_rows.hpp"
#include "tests/support/forage_process.hpp"

namespace forage {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kForage = FORAGE_BINARY;
const fs::path kScripts = fs::path(FORAGE_SOURCE_DIR) / "tools" / "cluster";

// The scenario and GA of every evolution here: small, and still a real
// evolution with a re-scoring at the end. The figures are core-seconds on the
// 2-core development machine.
const std::string kBase =
    " --seed 7 --set robots=6 --set resources=200 --set arena_size=10 --set rescore_trials=4"
    " --set rescore_finalists=2";
// 0.6 core-seconds.
const std::string kShort = kBase + " --set population=8 --set trials=2 --set duration=120 --set generations=4";
// 10 core-seconds, 0.2 a generation: there is time to interrupt it in the middle.
constexpr int kMediumGenerations = 50;
const std::string kMedium = kBase + " --set population=8 --set trials=2 --set duration=600 --set generations=" +
                            std::to_string(kMediumGenerations);
// About 1.2 core-seconds a generation on an idle machine (70 generations
// took 85 s on one core), so some 220 s on one core: well past a time limit of
// one minute plus the slack of Slurm's time-limit check (every 30 s; the
// limit was seen to strike at 90 s), even on a faster machine.
constexpr int kLongGenerations = 180;
const std::string kLong = kBase + " --set population=16 --set trials=4 --set duration=1200 --set generations=" +
                          std::to_string(kLongGenerations);
// Some 95 s on one core: well past the 40 s after which the warning of
// --signal=USR1@50 has come, even on a faster machine.
constexpr int kWarnedGenerations = 80;
const std::string kWarned = kBase + " --set population=16 --set trials=4 --set duration=1200 --set generations=" +
                            std::to_string(kWarnedGenerations);

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

using test_support::run_shell;

std::string history_without_timing(const fs::path& path) {
  return test_support::history_without_clock(read_text(path));
}

int saved_generation(const fs::path& run) {
  try {
    return ga::load_checkpoint((run / "checkpoint.bin").string()).generation;
  } catch (const InputError&) {  // not written yet
    return -1;
  }
}

// One job as `scontrol show job` describes it.
struct Job {
  std::string id;
  std::map<std::string, std::string> fields;  // JobState, ExitCode, RunTime, Restarts, ...
  std::string state() const { return fields.count("JobState") ? fields.at("JobState") : ""; }
  bool ended() const {
    static const std::set<std::string> final_states = {"COMPLETED", "FAILED",        "CANCELLED", "TIMEOUT",
                                                       "NODE_FAIL", "PREEMPTED",     "BOOT_FAIL", "DEADLINE",
                                                       "OUT_OF_MEMORY"};
    return final_states.count(state()) > 0;
  }
  // RunTime in seconds ("[D-]HH:MM:SS").
  double run_seconds() const {
    const std::string text = fields.count("RunTime") ? fields.at("RunTime") : "";
    int days = 0, hours = 0, minutes = 0, seconds = 0;
    if (std::sscanf(text.c_str(), "%d-%d:%d:%d", &days, &hours, &minutes, &seconds) == 4)
      return ((days * 24 + hours) * 60 + minutes) * 60 + seconds;
    if (std::sscanf(text.c_str(), "%d:%d:%d", &hours, &minutes, &seconds) == 3) return (hours * 60 + minutes) * 60 + seconds;
    return -1;
  }
};

Job show_job(const std::string& id) {
  Job job{id, {}};
  std::istringstream words(run_shell("scontrol show job -o " + id).output);
  for (std::string word; words >> word;) {
    const auto equals = word.find('=');
    if (equals != std::string::npos) job.fields[word.substr(0, equals)] = word.substr(equals + 1);
  }
  return job;
}

std::string describe(const Job& job) {
  std::string text = "job " + job.id + ":";
  for (const char* key : {"JobState", "Reason", "ExitCode", "RunTime", "TimeLimit", "Restarts"})
    if (job.fields.count(key)) text += std::string(" ") + key + "=" + job.fields.at(key);
  return text;
}

bool wait_until(const std::function<bool()>& condition, double seconds) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return condition();
}

// Whether srun launched the job's tasks. srun of Slurm 22.05 exits 0 when it
// could not ("task 0 launch failed: Unspecified error"), so such a job ends
// COMPLETED without forage having run, and only its log tells.
testing::AssertionResult tasks_launched(const std::string& log) {
  if (log.find("launch failed") == std::string::npos) return testing::AssertionSuccess();
  return testing::AssertionFailure() << "srun could not launch the job's tasks and exited 0 all the same:\n" << log;
}

// Why the cluster tests cannot run here (empty when they can).
std::string missing_cluster() {
#ifndef FORAGE_HAVE_MPI
  return "forage was built without MPI, and the job scripts run it under srun --mpi=pmix";
#endif
  if (run_shell("command -v sbatch && command -v scontrol && command -v srun").status != 0)
    return "Slurm's commands (sbatch, scontrol, srun) are not installed";
  std::string conf;
  if (const char* given = std::getenv("SLURM_CONF"); given != nullptr && *given != '\0') {
    conf = given;
  } else {
    const char* dir = std::getenv("FORAGE_SLURM_DIR");
    conf = std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp/forage-slurm") + "/slurm.conf";
  }
  if (!fs::exists(conf)) return "no Slurm configuration at " + conf + " (SLURM_CONF)";
  ::setenv("SLURM_CONF", conf.c_str(), 1);
  if (run_shell("scontrol ping").output.find("is UP") == std::string::npos)
    return "the Slurm controller of " + conf + " does not answer (scontrol ping)";
  const std::string states = run_shell("sinfo -h -o %t").output;
  if (states.find("idle") == std::string::npos && states.find("mix") == std::string::npos &&
      states.find("alloc") == std::string::npos)
    return "no node of " + conf + " is up (sinfo: " + states + ")";
  if (run_shell("srun --mpi=list").output.find("pmix") == std::string::npos)
    return "this Slurm has no PMIx plugin (srun --mpi=list)";
  return "";
}

class SlurmCluster : public testing::Test {
 protected:
  void SetUp() override {
    static const std::string missing = missing_cluster();
    if (!missing.empty()) {
      const std::string message = "Slurm cluster tests not run: " + missing +
                                  ". Start the one-machine cluster with `bash tools/cluster/local_slurm.sh start` "
                                  "(as root) and export SLURM_CONF as it says.";
      if (const char* required = std::getenv("FORAGE_REQUIRE_SLURM"); required != nullptr && *required == '1')
        FAIL() << message << " (FORAGE_REQUIRE_SLURM=1: a failure, not a skip)";
      GTEST_SKIP() << message;
    }
    root_ = fs::temp_directory_path() / ("forage_slurm_test_" + std::to_string(::getpid()) + "_" +
                                         testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override {
    for (const auto& id : jobs_) run_shell("scancel " + id);  // nothing is left queued or running
    if (!root_.empty() && !HasFailure()) fs::remove_all(root_);
  }

  fs::path dir(const std::string& name) {
    fs::create_directories(root_ / name);
    return root_ / name;
  }

  // sbatch [options] tools/cluster/SCRIPT arguments, run in `directory`,
  // its output in directory/NAME.out; the job id.
  std::string submit(const std::string& script, const std::string& options, const std::string& arguments,
                     const fs::path& directory, const std::string& name) {
    const std::string command = "cd " + directory.string() + " && env FORAGE=" + kForage +
                                " FORAGE_MPI_STATS=1 ASAN_OPTIONS=detect_leaks=0 sbatch --parsable --output=" +
                                (directory / (name + ".out")).string() + " " + options + " " +
                                (kScripts / script).string() + " " + arguments;
    const test_support::Result result = run_shell(command);
    std::string id = result.output.substr(0, result.output.find_first_of(";\n"));
    if (result.status != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
      ADD_FAILURE() << "sbatch failed: " << command << "\n" << result.output;
      return "";
    }
    jobs_.push_back(id);
    return id;
  }

  // Waits for the job to end (its processes gone); the job as it ended.
  Job wait_for_end(const std::string& id, double seconds = 900) {
    Job job;
    wait_until([&] { return (job = show_job(id)).ended(); }, seconds);
    EXPECT_TRUE(job.ended()) << "the job did not end in " << seconds << " s: " << describe(job);
    return job;
  }

  // The OpenMP run of `config`, uninterrupted: its run directory.
  fs::path reference(const std::string& config, const std::string& name = "reference") {
    const fs::path where = dir(name);
    const test_support::Result result =
        run_shell("cd " + where.string() + " && " + kForage + " evolve -d uniform --out run --threads 2" + config);
    EXPECT_EQ(result.status, 0) << result.output;
    return where / "run";
  }

  void expect_same_run(const fs::path& run, const fs::path& reference_run) {
    const std::string history = history_without_timing(reference_run / "history.csv");
    ASSERT_FALSE(history.empty());
    EXPECT_EQ(history_without_timing(run / "history.csv"), history) << run;
    EXPECT_EQ(read_text(run / "best.yaml"), read_text(reference_run / "best.yaml")) << run;
    // The rows, without the provenance comments (the run's command and place differ) and the rows
    // hash that covers them.
    const auto rescored = test_support::csv_rows(read_text(reference_run / "rescored.csv"));
    ASSERT_GT(rescored.size(), 1u);
    EXPECT_EQ(test_support::csv_rows(read_text(run / "rescored.csv")), rescored) << run;
  }

  fs::path root_;
  std::vector<std::string> jobs_;
};

TEST_F(SlurmCluster, EvolutionUnderSrunPmixWithTwoRanksEqualsTheOpenMpRun) {
  const fs::path expected = reference(kShort);
  const fs::path where = dir("job");
  const std::string id = submit("evolve.sbatch", "--ntasks=2", "run uniform" + kShort, where, "evolve");
  ASSERT_FALSE(id.empty());
  const Job job = wait_for_end(id);
  const std::string log = read_text(where / "evolve.out");
  ASSERT_EQ(job.state(), "COMPLETED") << describe(job) << "\n" << log;
  ASSERT_TRUE(tasks_launched(log));
  // Really one MPI job of 2 ranks, both running trials (FORAGE_MPI_STATS=1).
  const auto stats = log.find("forage: MPI trials per rank: 0:");
  ASSERT_NE(stats, std::string::npos) << log;
  const std::string line = log.substr(stats, log.find('\n', stats) - stats);
  EXPECT_EQ(line.find(" 1:0"), std::string::npos) << line;
  EXPECT_NE(line.find(" 1:"), std::string::npos) << line;
  EXPECT_NE(log.find("2 ranks x 1 threads"), std::string::npos) << log;
  expect_same_run(where / "run", expected);

  // The same submission once more, after the run finished: it is re-scored
  // and the same files are written again.
  const std::string again = submit("evolve.sbatch", "--ntasks=2", "run uniform" + kShort, where, "again");
  ASSERT_FALSE(again.empty());
  const Job repeated = wait_for_end(again);
  const std::string again_log = read_text(where / "again.out");
  ASSERT_EQ(repeated.state(), "COMPLETED") << describe(repeated) << "\n" << again_log;
  ASSERT_TRUE(tasks_launched(again_log));
  EXPECT_NE(again_log.find("Resuming run after generation 4 of 4"), std::string::npos) << again_log;
  expect_same_run(where / "run", expected);
}

// PMIx step directories left in /tmp by an earlier cluster, named after the
// next job ids, must not stop a launch (why: tools/cluster/local_slurm.sh).
TEST_F(SlurmCluster, LeftoverPmixDirectoriesInTmpDoNotStopALaunch) {
  const fs::path expected = reference(kShort);
  const fs::path where = dir("job");
  const test_support::Result probe = run_shell("cd " + where.string() + " && sbatch --parsable --output=/dev/null --wrap true");
  ASSERT_EQ(probe.status, 0) << probe.output;
  const long probe_id = std::stol(probe.output);
  jobs_.push_back(std::to_string(probe_id));
  std::vector<fs::path> planted;
  for (long id = probe_id + 1; id <= probe_id + 5; ++id) {
    // /tmp itself, not TMPDIR: the plugin's default is slurm.conf's TmpFS, /tmp.
    const fs::path leftover =
        fs::path("/tmp") / ("spmix_appdir_" + std::to_string(::getuid()) + "_" + std::to_string(id) + ".0");
    if (fs::exists(leftover)) continue;  // not ours to remove afterwards
    fs::create_directories(leftover / "0");
    planted.push_back(leftover);
  }
  const std::string id = submit("evolve.sbatch", "--ntasks=2", "run uniform" + kShort, where, "evolve");
  const Job job = id.empty() ? Job{} : wait_for_end(id);
  for (const auto& path : planted) fs::remove_all(path);
  ASSERT_FALSE(id.empty());
  const std::string log = read_text(where / "evolve.out");
  ASSERT_EQ(job.state(), "COMPLETED") << describe(job) << "\n" << log;
  ASSERT_TRUE(tasks_launched(log));
  expect_same_run(where / "run", expected);
}

TEST_F(SlurmCluster, CancelledJobIsContinuedByAFollowUpJobToTheUninterruptedResult) {
  const fs::path expected = reference(kMedium);
  const fs::path where = dir("job");
  const std::string first = submit("evolve.sbatch", "--ntasks=2", "run uniform" + kMedium, where, "first");
  ASSERT_FALSE(first.empty());
  // The follow-up is queued at once, as a user would chain it.
  const std::string second =
      submit("evolve.sbatch", "--ntasks=2 --dependency=afterany:" + first, "run uniform" + kMedium, where, "second");
  ASSERT_FALSE(second.empty());
  ASSERT_TRUE(wait_until([&] { return saved_generation(where / "run") >= 2; }, 300)) << describe(show_job(first));
  const int before = saved_generation(where / "run");
  ASSERT_LT(before, kMediumGenerations) << "the run ended before it could be cancelled";
  ASSERT_EQ(run_shell("scancel " + first).status, 0);

  const Job cancelled = wait_for_end(first);
  const std::string log = read_text(where / "first.out");
  EXPECT_EQ(cancelled.state(), "CANCELLED") << describe(cancelled);
  // forage abandoned the generation in progress and said so before KillWait ran out.
  EXPECT_NE(log.find("forage: SIGTERM received: abandoning the trials in progress"), std::string::npos) << log;
  EXPECT_NE(log.find("forage: interrupted after generation"), std::string::npos) << log;
  const int saved = saved_generation(where / "run");
  EXPECT_GE(saved, before) << log;
  EXPECT_LT(saved, kMediumGenerations);

  const Job follow_up = wait_for_end(second);
  const std::string second_log = read_text(where / "second.out");
  ASSERT_EQ(follow_up.state(), "COMPLETED") << describe(follow_up) << "\n" << second_log;
  ASSERT_TRUE(tasks_launched(second_log));
  EXPECT_NE(second_log.find("Resuming run after generation " + std::to_string(saved) + " of " + std::to_string(kMediumGenerations)), std::string::npos)
      << second_log;
  expect_same_run(where / "run", expected);
}

TEST_F(SlurmCluster, JobAtItsTimeLimitStopsWithinKillWaitAndAFollowUpJobContinuesIt) {
  const fs::path where = dir("job");
  // One rank on one core, so that the run outlasts the one-minute limit.
  const std::string first =
      submit("evolve.sbatch", "--ntasks=1 --time=1", "run uniform" + kLong, where, "first");
  ASSERT_FALSE(first.empty());
  const std::string second =
      submit("evolve.sbatch", "--ntasks=2 --dependency=afterany:" + first, "run uniform" + kLong, where, "second");
  ASSERT_FALSE(second.empty());
  // The uninterrupted run meanwhile, beside the one-core job.
  auto expected = std::async(std::launch::async, [&] {
    const fs::path place = dir("reference");
    return run_shell("cd " + place.string() + " && exec " + kForage + " evolve -d uniform --out run --threads 2" + kLong);
  });

  const Job limited = wait_for_end(first, 300);
  const std::string log = read_text(where / "first.out");
  EXPECT_EQ(limited.state(), "TIMEOUT") << describe(limited) << "\n" << log;
  EXPECT_NE(log.find("DUE TO TIME LIMIT"), std::string::npos) << log;
  // No warning signal was asked for: Slurm's SIGTERM at the limit, and forage
  // stopped by itself (its last words are there) before the SIGKILL.
  EXPECT_NE(log.find("forage: SIGTERM received: abandoning the trials in progress"), std::string::npos) << log;
  EXPECT_NE(log.find("forage: interrupted after generation"), std::string::npos) << log;
  const int saved = saved_generation(where / "run");
  EXPECT_GE(saved, 1);
  EXPECT_LT(saved, kLongGenerations) << "the run finished before its time limit: make kLong longer";

  const Job follow_up = wait_for_end(second, 900);
  ASSERT_EQ(follow_up.state(), "COMPLETED") << describe(follow_up) << "\n" << read_text(where / "second.out");
  ASSERT_TRUE(tasks_launched(read_text(where / "second.out")));
  const test_support::Result uninterrupted = expected.get();
  ASSERT_EQ(uninterrupted.status, 0) << uninterrupted.output;
  expect_same_run(where / "run", root_ / "reference" / "run");
}

TEST_F(SlurmCluster, WarningSignalStopsTheJobBeforeItsTimeLimit) {
  const fs::path where = dir("job");
  // SIGUSR1 50 s before the one-minute limit. Slurm may send it "up to 60
  // seconds earlier than specified" (sbatch(1)), so at once: it came 2 s after
  // the start in one CI run, before forage had its handlers and killed it
  // (exit 138); they are now the first thing main() does.
  const std::string first =
      submit("evolve.sbatch", "--ntasks=1 --time=1 --signal=USR1@50", "run uniform" + kWarned, where, "first");
  ASSERT_FALSE(first.empty());
  const std::string second =
      submit("evolve.sbatch", "--ntasks=2 --dependency=afterany:" + first, "run uniform" + kWarned, where, "second");
  ASSERT_FALSE(second.empty());
  auto expected = std::async(std::launch::async, [&] {
    const fs::path place = dir("reference");
    return run_shell("cd " + place.string() + " && exec " + kForage + " evolve -d uniform --out run --threads 2" + kWarned);
  });

  const Job warned = wait_for_end(first, 300);
  const std::string log = read_text(where / "first.out");
  // forage saved and exited with 130 on the warning, before the limit.
  EXPECT_EQ(warned.state(), "FAILED") << describe(warned) << "\n" << log;
  EXPECT_EQ(warned.fields.at("ExitCode"), "130:0") << describe(warned);
  EXPECT_LT(warned.run_seconds(), 60) << describe(warned);
  EXPECT_EQ(log.find("DUE TO TIME LIMIT"), std::string::npos) << log;
  EXPECT_NE(log.find("forage: SIGUSR1 received"), std::string::npos) << log;
  EXPECT_NE(log.find("forage: interrupted after generation"), std::string::npos) << log;
  const int saved = saved_generation(where / "run");
  EXPECT_GE(saved, 1);
  EXPECT_LT(saved, kWarnedGenerations);

  const Job follow_up = wait_for_end(second, 900);
  ASSERT_EQ(follow_up.state(), "COMPLETED") << describe(follow_up) << "\n" << read_text(where / "second.out");
  ASSERT_TRUE(tasks_launched(read_text(where / "second.out")));
  const test_support::Result uninterrupted = expected.get();
  ASSERT_EQ(uninterrupted.status, 0) << uninterrupted.output;
  expect_same_run(where / "run", root_ / "reference" / "run");
}

TEST_F(SlurmCluster, RequeuedJobContinuesFromItsCheckpoint) {
  const fs::path expected = reference(kMedium);
  const fs::path where = dir("job");
  const std::string id = submit("evolve.sbatch", "--ntasks=2", "run uniform" + kMedium, where, "evolve");
  ASSERT_FALSE(id.empty());
  ASSERT_TRUE(wait_until([&] { return saved_generation(where / "run") >= 2; }, 300)) << describe(show_job(id));
  ASSERT_LT(saved_generation(where / "run"), kMediumGenerations) << "the run ended before it could be requeued";
  ASSERT_EQ(run_shell("scontrol requeue " + id).status, 0);
  // Slurm holds a requeued job for a while (BeginTime); release it now.
  ASSERT_TRUE(wait_until([&] { return show_job(id).state() == "PENDING"; }, 120)) << describe(show_job(id));
  const int saved = saved_generation(where / "run");
  EXPECT_GE(saved, 2);
  // slurmd refuses to launch a job whose credential was revoked in the same
  // second ("Job credential revoked", the job then FAILED with exit 1), and a
  // fast requeue reaches PENDING within that second: let two seconds pass.
  std::this_thread::sleep_for(std::chrono::seconds(2));
  ASSERT_EQ(run_shell("scontrol update jobid=" + id + " StartTime=now").status, 0);

  const Job job = wait_for_end(id);
  const std::string log = read_text(where / "evolve.out");  // both runs: --open-mode=append
  ASSERT_EQ(job.state(), "COMPLETED") << describe(job) << "\n" << log;
  ASSERT_TRUE(tasks_launched(log));
  EXPECT_EQ(job.fields.at("Restarts"), "1") << describe(job);
  EXPECT_NE(log.find("DUE TO JOB REQUEUE"), std::string::npos) << log;
  EXPECT_NE(log.find("forage: SIGTERM received"), std::string::npos) << log;
  EXPECT_NE(log.find("restart 1:"), std::string::npos) << log;
  // The second start continued the first one's checkpoint.
  EXPECT_NE(log.find("Resuming run after generation " + std::to_string(saved) + " of " + std::to_string(kMediumGenerations)), std::string::npos) << log;
  expect_same_run(where / "run", expected);
}

// The process of task `task` of job `id` (found by its environment), or 0.
pid_t task_process(const std::string& id, int task) {
  const std::string job_entry = "SLURM_JOB_ID=" + id, task_entry = "SLURM_PROCID=" + std::to_string(task);
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    if (read_text(entry.path() / "cmdline").find(kForage) != 0) continue;
    const std::string environ = read_text(entry.path() / "environ");
    bool has_job = false, has_task = false;
    for (std::size_t at = 0; at < environ.size();) {
      const std::size_t end = environ.find('\0', at);
      const std::string item = environ.substr(at, end == std::string::npos ? std::string::npos : end - at);
      has_job |= item == job_entry;
      has_task |= item == task_entry;
      if (end == std::string::npos) break;
      at = end + 1;
    }
    if (has_job && has_task) return static_cast<pid_t>(std::stoi(name));
  }
  return 0;
}

TEST_F(SlurmCluster, LostRankEndsTheJobAndAFollowUpJobContinuesIt) {
  // What a failed node does to the run: its ranks vanish (here: kill -9 of
  // rank 1). The step ends at once (--kill-on-bad-exit), the run directory
  // holds the last completed generation, and the follow-up job continues.
  const fs::path expected = reference(kMedium);
  const fs::path where = dir("job");
  const std::string first = submit("evolve.sbatch", "--ntasks=2", "run uniform" + kMedium, where, "first");
  ASSERT_FALSE(first.empty());
  const std::string second =
      submit("evolve.sbatch", "--ntasks=2 --dependency=afterany:" + first, "run uniform" + kMedium, where, "second");
  ASSERT_FALSE(second.empty());
  ASSERT_TRUE(wait_until([&] { return saved_generation(where / "run") >= 2; }, 300)) << describe(show_job(first));
  ASSERT_LT(saved_generation(where / "run"), kMediumGenerations) << "the run ended before a rank could be lost";
  const pid_t rank_one = task_process(first, 1);
  ASSERT_GT(rank_one, 0) << "rank 1 of job " << first << " not found";
  const auto lost_at = Clock::now();
  ASSERT_EQ(::kill(rank_one, SIGKILL), 0);

  const Job failed = wait_for_end(first, 120);
  const double seconds = std::chrono::duration<double>(Clock::now() - lost_at).count();
  const std::string log = read_text(where / "first.out");
  EXPECT_EQ(failed.state(), "FAILED") << describe(failed) << "\n" << log;
  EXPECT_LT(seconds, 60) << "the job lingered after losing a rank\n" << log;
  const int saved = saved_generation(where / "run");
  EXPECT_GE(saved, 2);

  const Job follow_up = wait_for_end(second);
  const std::string second_log = read_text(where / "second.out");
  ASSERT_EQ(follow_up.state(), "COMPLETED") << describe(follow_up) << "\n" << second_log;
  ASSERT_TRUE(tasks_launched(second_log));
  EXPECT_NE(second_log.find("Resuming run after generation " + std::to_string(saved) + " of " + std::to_string(kMediumGenerations)), std::string::npos)
      << second_log;
  expect_same_run(where / "run", expected);
}

TEST_F(SlurmCluster, CompareJobCancelledAndSubmittedAgainWritesTheUninterruptedFiles) {
  const std::string arguments =
      "out --distributions uniform,clustered --algorithms ADMA,CPFA_u,DDSA --runs 200 --set duration=1800 "
      "--set robots=6 --set resources=200 --set arena_size=10";
  const fs::path reference_place = dir("reference");
  const test_support::Result uninterrupted =
      run_shell("cd " + reference_place.string() + " && " + kForage + " compare --threads 2 --out " + arguments);
  ASSERT_EQ(uninterrupted.status, 0) << uninterrupted.output;

  const fs::path where = dir("job");
  const std::string first = submit("compare.sbatch", "--ntasks=2", arguments, where, "first");
  ASSERT_FALSE(first.empty());
  ASSERT_TRUE(wait_until([&] { return show_job(first).state() == "RUNNING"; }, 120)) << describe(show_job(first));
  std::this_thread::sleep_for(std::chrono::seconds(3));  // in the middle of its 22 core-seconds of trials
  ASSERT_FALSE(fs::exists(where / "out" / "report.md")) << "the comparison ended before it could be cancelled";
  ASSERT_EQ(run_shell("scancel " + first).status, 0);
  const Job cancelled = wait_for_end(first);
  EXPECT_EQ(cancelled.state(), "CANCELLED") << describe(cancelled);
  EXPECT_FALSE(fs::exists(where / "out" / "report.md"));

  const std::string second = submit("compare.sbatch", "--ntasks=2", arguments, where, "second");
  ASSERT_FALSE(second.empty());
  const Job done = wait_for_end(second);
  ASSERT_EQ(done.state(), "COMPLETED") << describe(done) << "\n" << read_text(where / "second.out");
  ASSERT_TRUE(tasks_launched(read_text(where / "second.out")));

  // The same files, byte for byte.
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(reference_place / "out")) names.insert(entry.path().filename());
  std::set<std::string> written;
  for (const auto& entry : fs::directory_iterator(where / "out")) written.insert(entry.path().filename());
  EXPECT_EQ(written, names);
  for (const auto& name : names)
    EXPECT_EQ(read_text(where / "out" / name), read_text(reference_place / "out" / name)) << name;

  // Once complete, submitting it again changes nothing.
  const auto before = fs::last_write_time(where / "out" / "report.md");
  const std::string third = submit("compare.sbatch", "--ntasks=2", arguments, where, "third");
  ASSERT_FALSE(third.empty());
  const Job again = wait_for_end(third);
  EXPECT_EQ(again.state(), "COMPLETED") << describe(again);
  EXPECT_NE(read_text(where / "third.out").find("already holds a complete comparison"), std::string::npos)
      << read_text(where / "third.out");
  EXPECT_EQ(fs::last_write_time(where / "out" / "report.md"), before);
}

TEST_F(SlurmCluster, StudyAsAJobArrayWritesTheOneMachineReport) {
  const auto report_without_cost = [](const fs::path& study) {
    const std::string report = read_text(study / "report.md");
    return report.substr(0, report.find("\n## Cost"));
  };
  const fs::path reference_place = dir("reference");
  const test_support::Result one_machine =
      run_shell("cd " + reference_place.string() + " && " + kForage + " reproduce --out study --scale tiny --threads 2");
  ASSERT_EQ(one_machine.status, 0) << one_machine.output;
  // The study's stages, as the one-machine run counts them: the array runs five, the dependent job the rest.
  const int stages = std::atoi(one_machine.output.substr(one_machine.output.rfind('\n', one_machine.output.find(" stages run")) + 1).c_str());
  ASSERT_GT(stages, 5) << one_machine.output;
  const std::string expected = report_without_cost(reference_place / "study");
  ASSERT_NE(expected.find("## Flexibility"), std::string::npos) << expected;

  const fs::path where = dir("cluster");
  const auto submit_study = [&] {
    const test_support::Result submitted =
        run_shell("cd " + where.string() + " && env FORAGE=" + kForage + " ASAN_OPTIONS=detect_leaks=0 bash " +
              (kScripts / "reproduce.sh").string() + " study --scale tiny -- --cpus-per-task=1");
    EXPECT_EQ(submitted.status, 0) << submitted.output;
    std::string array, rest;
    std::istringstream lines(submitted.output);
    for (std::string word, id; lines >> word >> id;) (word == "array" ? array : rest) = id;
    jobs_.push_back(array);
    jobs_.push_back(rest);
    return std::make_pair(array, rest);
  };
  const auto [array, rest] = submit_study();
  ASSERT_FALSE(array.empty());
  ASSERT_FALSE(rest.empty());
  const Job done = wait_for_end(rest);
  ASSERT_EQ(done.state(), "COMPLETED") << describe(done) << "\n" << read_text(where / "study.logs" / ("rest-" + rest + ".out"));
  // Each array task ran its one evolution, and the dependent job none.
  const char* distributions[] = {"uniform", "clustered", "powerlaw", "jumble", "mystery"};
  for (int task = 0; task < 5; ++task) {
    const std::string log = read_text(where / "study.logs" / ("evolve-" + array + "_" + std::to_string(task) + ".out"));
    EXPECT_NE(log.find(std::string("evolve/") + distributions[task] + " done;"), std::string::npos) << log;
  }
  const std::string rest_log = read_text(where / "study.logs" / ("rest-" + rest + ".out"));
  EXPECT_NE(rest_log.find(std::to_string(stages - 5) + " stages run, 5 finished before"), std::string::npos) << rest_log;
  EXPECT_EQ(report_without_cost(where / "study"), expected);

  // Submitted again, the finished study is left as it is.
  const auto [array_again, rest_again] = submit_study();
  ASSERT_FALSE(rest_again.empty());
  const Job again = wait_for_end(rest_again);
  EXPECT_EQ(again.state(), "COMPLETED") << describe(again);
  const std::string again_log = read_text(where / "study.logs" / ("rest-" + rest_again + ".out"));
  EXPECT_NE(again_log.find("0 stages run, " + std::to_string(stages) + " finished before"), std::string::npos) << again_log;
  EXPECT_NE(again_log.find("(study: nothing left to run)"), std::string::npos) << again_log;
  EXPECT_EQ(report_without_cost(where / "study"), expected);
}

}  // namespace
}  // namespace forage
