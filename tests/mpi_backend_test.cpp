// The MPI back-end end to end: `forage` under `mpirun --oversubscribe -np 3`
// gives the same results as the plain OpenMP run, resumes exactly, and a lost
// worker rank stops the run in bounded time with a message naming the rank,
// leaving a directory that resumes.
//
// Skipped (with a message) when forage was built without MPI or mpirun is not
// installed. Subprocesses run with ASAN_OPTIONS=detect_leaks=0: Open MPI's
// own allocations are reported as leaks by LeakSanitizer.
#include <gtest/gtest.h>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "evaluators/mpi_backend.hpp"
#include "tests/support/csv_rows.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kForage = FORAGE_BINARY;
const std::string kEnv = "env ASAN_OPTIONS=detect_leaks=0 ";
const std::string kMpirun = "mpirun --allow-run-as-root --oversubscribe ";
// Small, fast, and still a real evolution.
const std::string kScenario = " --set duration=120 --set robots=6 --set resources=200 --set arena_size=10";
const std::string kGa = " --set population=8 --set trials=2";

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Outcome {
  int exit_code = -1;  // 128 + signal when killed by one
  bool timed_out = false;
  double seconds = 0;
  std::string out;
  std::string err;
};

class Process {
 public:
  // Runs `command` with /bin/sh in `directory`, in its own process group.
  Process(const std::string& command, const fs::path& directory) : out_(directory / ".out"), err_(directory / ".err") {
    start_ = Clock::now();
    pid_ = fork();
    if (pid_ == 0) {
      setpgid(0, 0);
      if (chdir(directory.c_str()) != 0) _exit(127);
      const int out = open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(out, 1);
      dup2(err, 2);
      execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  pid_t pid() const { return pid_; }
  bool running() {
    int status = 0;
    if (done_) return false;
    if (waitpid(pid_, &status, WNOHANG) == pid_) finish(status);
    return !done_;
  }
  // Waits at most `limit` seconds; on time-out kills the whole group.
  Outcome wait(double limit) {
    const auto deadline = start_ + std::chrono::duration<double>(limit);
    while (running() && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (!done_) {
      outcome_.timed_out = true;
      kill(-pid_, SIGKILL);
      int status = 0;
      waitpid(pid_, &status, 0);
      finish(status);
    }
    outcome_.out = read_text(out_);
    outcome_.err = read_text(err_);
    return outcome_;
  }

 private:
  void finish(int status) {
    done_ = true;
    outcome_.seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    outcome_.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  fs::path out_, err_;
  pid_t pid_ = -1;
  Clock::time_point start_;
  bool done_ = false;
  Outcome outcome_;
};

Outcome run(const std::string& command, const fs::path& directory, double limit = 120) {
  return Process(command, directory).wait(limit);
}

// Every process whose environment holds `marker` and OMPI_COMM_WORLD_RANK=rank.
std::vector<pid_t> ranks_with(const std::string& marker, int rank) {
  std::vector<pid_t> found;
  const std::string rank_entry = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string environ = read_text(entry.path() / "environ");
    bool has_marker = false, has_rank = false;
    for (std::size_t at = 0; at < environ.size();) {
      const std::size_t end = environ.find('\0', at);
      const std::string item = environ.substr(at, end == std::string::npos ? std::string::npos : end - at);
      has_marker |= item == marker;
      has_rank |= item == rank_entry;
      if (end == std::string::npos) break;
      at = end + 1;
    }
    if (has_marker && has_rank) found.push_back(static_cast<pid_t>(std::stoi(name)));
  }
  return found;
}

// A JSON summary without its "command" field (it records --threads).
std::string without_command(std::string json) {
  const auto start = json.find("\"command\":\"");
  if (start == std::string::npos) return json;
  const auto end = json.find('"', start + 11);
  return json.erase(start, end == std::string::npos ? std::string::npos : end + 1 - start);
}

std::string history_without_timing(const fs::path& path) {
  return forage::test_support::history_without_clock(read_text(path));
}

class MpiBackend : public testing::Test {
 protected:
  void SetUp() override {
#ifndef FORAGE_HAVE_MPI
    GTEST_SKIP() << "forage was built without MPI (FORAGE_WITH_MPI=OFF or no MPI found)";
#endif
    if (std::system("command -v mpirun > /dev/null 2>&1") != 0)
      GTEST_SKIP() << "mpirun is not installed (apt-get install openmpi-bin libopenmpi-dev)";
    root_ = fs::temp_directory_path() / ("forage_mpi_test_" + std::to_string(getpid()) + "_" +
                                         testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override {
    if (!root_.empty() && !HasFailure()) fs::remove_all(root_);
  }
  fs::path dir(const std::string& name) {
    fs::create_directories(root_ / name);
    return root_ / name;
  }
  static std::string mpirun(int ranks, const std::string& env = "") {
    return kEnv + env + " " + kMpirun + "-np " + std::to_string(ranks) + " " + kForage;
  }
  static std::string plain(const std::string& env = "") { return kEnv + env + " " + kForage; }
  fs::path root_;
};

TEST_F(MpiBackend, EvaluateMatchesOpenMpAtAnyRankAndThreadCount) {
  const std::string args = " evaluate CPFA_u -d uniform --trials 6 --set duration=120 --json";
  const auto reference = run(plain() + args, dir("a"));
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  ASSERT_NE(reference.out.find("\"runs\":["), std::string::npos) << reference.out;
  struct Case {
    int ranks;
    std::string env;
    std::string extra;
  };
  const std::vector<Case> cases = {
      {3, "", ""},                                       // the brief's command
      {3, "FORAGE_MPI_ROOT_THREADS=0", ""},               // every trial on the workers
      {2, "FORAGE_MPI_ROOT_THREADS=0", " --threads 2"},   // hybrid: 1 worker rank x 2 threads
      {4, "", " --threads 1"},                            // 4 ranks x 1 thread
  };
  for (const Case& c : cases) {
    const auto outcome = run(mpirun(c.ranks, c.env + " FORAGE_MPI_STATS=1") + args + c.extra, dir("b"));
    ASSERT_EQ(outcome.exit_code, 0) << c.ranks << " ranks " << c.env << "\n" << outcome.err;
    EXPECT_EQ(without_command(outcome.out), without_command(reference.out)) << c.ranks << " ranks " << c.env << c.extra;
    EXPECT_NE(outcome.err.find("forage: MPI trials per rank: 0:"), std::string::npos) << outcome.err;
    if (!c.env.empty()) {
      EXPECT_NE(outcome.err.find(" 0:0 "), std::string::npos) << outcome.err;
    }
  }
}

// resources_file: the workers run rank 0's layout (it travels in the batch),
// so the trials are the plain run's.
TEST_F(MpiBackend, AResourcesFileRunsTheSameOnEveryRank) {
  std::string layout = "x,y\n";
  for (int i = 0; i < 64; ++i) layout += std::to_string(2.0 + (i % 8) * 0.15) + "," + std::to_string(-3.0 + (i / 8) * 0.15) + "\n";
  const fs::path file = dir("layout") / "piles.csv";
  std::ofstream(file) << layout;
  const std::string args =
      " evaluate CPFA_c -d clustered --trials 6 --set duration=120 --set robots=6 --json --set resources_file=" + file.string();
  const auto reference = run(plain() + args, dir("a"));
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  ASSERT_NE(reference.out.find("resources_file_hash"), std::string::npos) << reference.out;
  const auto outcome = run(mpirun(3, "FORAGE_MPI_ROOT_THREADS=0") + args, dir("b"));  // every trial on a worker
  ASSERT_EQ(outcome.exit_code, 0) << outcome.err;
  EXPECT_EQ(without_command(outcome.out), without_command(reference.out));
}

TEST_F(MpiBackend, EvolveMatchesOpenMpAndResumesExactly) {
  const std::string args = " evolve -d uniform --out run --seed 7" + kScenario + kGa;
  const auto reference = run(plain() + args + " --set generations=4", dir("openmp"));
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  const auto mpi = run(mpirun(3) + args + " --set generations=4", dir("mpi"));
  ASSERT_EQ(mpi.exit_code, 0) << mpi.err;
  const std::string history = history_without_timing(root_ / "openmp/run/history.csv");
  ASSERT_NE(history.find("\n3,"), std::string::npos) << history;  // 4 generations
  EXPECT_EQ(history_without_timing(root_ / "mpi/run/history.csv"), history);
  EXPECT_EQ(read_text(root_ / "mpi/run/best.yaml"), read_text(root_ / "openmp/run/best.yaml"));

  // 2 generations, then a resume to 4, both under mpirun (rank 0 only
  // dispatching, so every trial crosses the wire).
  const auto first = run(mpirun(3, "FORAGE_MPI_ROOT_THREADS=0") + args + " --set generations=2", dir("resumed"));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(history_without_timing(root_ / "resumed/run/history.csv"), history);
  const auto resumed = run(mpirun(3, "FORAGE_MPI_ROOT_THREADS=0") + " resume run --generations 4", dir("resumed"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(history_without_timing(root_ / "resumed/run/history.csv"), history);
  EXPECT_EQ(read_text(root_ / "resumed/run/best.yaml"), read_text(root_ / "openmp/run/best.yaml"));
}

// Adaptive trials race genomes in rounds of uneven batches (8 genomes on the
// first seed, the fitter 4 on the second): the history, its simulated hours
// and the best are the same at 1 and 2 threads and at 3 ranks.
TEST_F(MpiBackend, AdaptiveTrialsMatchAtAnyThreadAndRankCount) {
  const std::string args =
      " evolve -d uniform --out run --seed 7" + kScenario + kGa + " --set adaptive_trials=1 --set generations=3";
  const auto reference = run(plain() + args + " --threads 1", dir("one"));
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  const std::string history = history_without_timing(root_ / "one/run/history.csv");
  // 8 x 1 + 4 x 1 evaluations a generation: 36 after 3, and 36 x 120 s = 1.2 simulated hours.
  ASSERT_NE(history.find("\n3,"), std::string::npos) << history;
  EXPECT_NE(history.find(",36,0.4,1.2,"), std::string::npos) << history;
  const auto two_threads = run(plain() + args + " --threads 2", dir("two"));
  ASSERT_EQ(two_threads.exit_code, 0) << two_threads.err;
  EXPECT_EQ(history_without_timing(root_ / "two/run/history.csv"), history);
  const auto mpi = run(mpirun(3, "FORAGE_MPI_ROOT_THREADS=0") + args, dir("mpi"));
  ASSERT_EQ(mpi.exit_code, 0) << mpi.err;
  EXPECT_EQ(history_without_timing(root_ / "mpi/run/history.csv"), history);
  EXPECT_EQ(read_text(root_ / "mpi/run/best.yaml"), read_text(root_ / "one/run/best.yaml"));
}

TEST_F(MpiBackend, CompareMatchesOpenMp) {
  const std::string args = " compare --out out --distributions uniform,jumble --algorithms ADMA,CPFA_u,DDSA -n 4" + kScenario;
  const auto reference = run(plain() + args, dir("openmp"));
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  const auto mpi = run(mpirun(3) + args, dir("mpi"));
  ASSERT_EQ(mpi.exit_code, 0) << mpi.err;
  const std::string runs = read_text(root_ / "openmp/out/runs.csv");
  ASSERT_FALSE(runs.empty());
  EXPECT_EQ(read_text(root_ / "mpi/out/runs.csv"), runs);
}

// A longer evolution, so there is time to kill a rank in the middle of it.
const std::string kLongEvolve = " evolve -d uniform --out run --seed 11 --set duration=600 --set robots=6 "
                                "--set resources=200 --set arena_size=10 --set population=8 --set trials=2 "
                                "--set generations=25";

void expect_resumes_to_uninterrupted(const fs::path& killed, const fs::path& reference_directory) {
  const auto reference = run(kEnv + kForage + kLongEvolve, reference_directory);
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  const auto resumed = run(kEnv + kForage + " resume run", killed);  // without mpirun
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(history_without_timing(killed / "run/history.csv"),
            history_without_timing(reference_directory / "run/history.csv"));
  EXPECT_EQ(read_text(killed / "run/best.yaml"), read_text(reference_directory / "run/best.yaml"));
}

TEST_F(MpiBackend, KilledWorkerStopsTheRunAndTheDirectoryResumes) {
  // kill -9 from outside, as a crash or the OOM killer would.
  const std::string marker = "FORAGE_TEST_MARKER=" + root_.filename().string();
  Process job(mpirun(3, marker + " FORAGE_MPI_TIMEOUT=10") + kLongEvolve, dir("killed"));
  const fs::path history = root_ / "killed/run/history.csv";
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  // Wait for generation 1 to be saved, so there is a checkpoint to resume.
  const auto saved_lines = [&] {
    const std::string text = read_text(history);
    return std::count(text.begin(), text.end(), '\n');
  };
  while (Clock::now() < deadline && job.running() && saved_lines() < 3)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto victims = ranks_with(marker, 2);
  ASSERT_EQ(victims.size(), 1u) << "rank 2 not found (or the run ended first)";
  ASSERT_TRUE(job.running());
  kill(victims[0], SIGKILL);
  const auto outcome = job.wait(60);
  EXPECT_FALSE(outcome.timed_out) << "the job hung after a rank was killed";
  EXPECT_NE(outcome.exit_code, 0);
  EXPECT_LT(outcome.seconds, 60);
  // Open MPI's runtime notices the death and ends the job itself; its message
  // names the rank ("process rank 2 ... exited on signal 9").
  EXPECT_NE(outcome.err.find("rank 2"), std::string::npos) << outcome.err;
  expect_resumes_to_uninterrupted(root_ / "killed", dir("reference"));
}

TEST_F(MpiBackend, SilentWorkerStopsTheRunAndTheDirectoryResumes) {
  // Rank 2 stops itself (SIGSTOP) after 30 trials: alive to the runtime but
  // silent, so only forage's own time-out can notice it.
  const auto outcome = run(mpirun(3, "FORAGE_MPI_TIMEOUT=3 FORAGE_MPI_TEST_FAULT=hang:2:30") + kLongEvolve,
                           dir("silent"), 90);
  EXPECT_FALSE(outcome.timed_out) << "the job hung on a silent rank";
  EXPECT_EQ(outcome.exit_code, 1) << outcome.err;
  EXPECT_NE(outcome.err.find("forage: error: MPI rank 2 (host "), std::string::npos) << outcome.err;
  EXPECT_NE(outcome.err.find("stopped responding"), std::string::npos) << outcome.err;
  EXPECT_NE(outcome.err.find("forage resume"), std::string::npos) << outcome.err;
  expect_resumes_to_uninterrupted(root_ / "silent", dir("reference"));
}

TEST_F(MpiBackend, SigtermToEveryRankStopsCleanlyAndTheDirectoryResumes) {
  // What Slurm does at a time limit or on scancel: SIGTERM to every rank at
  // once. Rank 0 abandons the generation in progress, stops the workers (which
  // outlive the signal for that) and exits with 130, not killed by a rank.
  const std::string marker = "FORAGE_TEST_MARKER=" + root_.filename().string();
  Process job(mpirun(3, marker) + kLongEvolve, dir("signalled"));
  const fs::path run_directory = root_ / "signalled/run";
  const auto generation = [&] {
    const std::string text = read_text(run_directory / "history.csv");
    return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  };
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  while (Clock::now() < deadline && job.running() && generation() < 3)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(job.running()) << "the run ended first";
  std::vector<pid_t> ranks;
  for (int rank = 0; rank < 3; ++rank)
    for (const pid_t pid : ranks_with(marker, rank)) ranks.push_back(pid);
  ASSERT_EQ(ranks.size(), 3u);
  for (const pid_t pid : ranks) kill(pid, SIGTERM);
  const auto outcome = job.wait(60);
  EXPECT_FALSE(outcome.timed_out);
  EXPECT_EQ(outcome.exit_code, 130) << outcome.err;
  EXPECT_NE(outcome.err.find("forage: SIGTERM received: abandoning the trials in progress"), std::string::npos)
      << outcome.err;
  EXPECT_NE(outcome.err.find("forage: interrupted after generation"), std::string::npos) << outcome.err;
  expect_resumes_to_uninterrupted(root_ / "signalled", dir("reference"));
}

TEST(LaunchedWorldSize, ReadsMpirunAndSrunWithPmix) {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "SLURM_STEP_NUM_TASKS"}) unsetenv(name);
  EXPECT_EQ(forage::evaluators::launched_world_size(), 1);
  setenv("SLURM_STEP_NUM_TASKS", "4", 1);  // srun without an MPI plugin: not one MPI job
  EXPECT_EQ(forage::evaluators::launched_world_size(), 1);
  setenv("PMIX_RANK", "0", 1);  // srun --mpi=pmix
  EXPECT_EQ(forage::evaluators::launched_world_size(), 4);
  setenv("OMPI_COMM_WORLD_SIZE", "3", 1);  // mpirun (which sets PMIX_RANK too)
  EXPECT_EQ(forage::evaluators::launched_world_size(), 3);
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "SLURM_STEP_NUM_TASKS"}) unsetenv(name);
}

TEST_F(MpiBackend, SrunWithoutAnMpiPluginIsSaidToRunEachTaskAlone) {
  const auto outcome = run(plain("SLURM_STEP_NUM_TASKS=2 SLURM_PROCID=0") +
                               " evaluate CPFA_u -d uniform --trials 2 --set duration=10 --json",
                           dir("a"));
  ASSERT_EQ(outcome.exit_code, 0) << outcome.err;
  EXPECT_NE(outcome.err.find("srun started 2 tasks without an MPI plugin"), std::string::npos) << outcome.err;
  EXPECT_NE(outcome.err.find("srun --mpi=pmix"), std::string::npos) << outcome.err;
}

TEST_F(MpiBackend, PlainRunStaysPlain) {
  // Without mpirun MPI is never initialised: no MPI output, no MPI statistics.
  const auto outcome =
      run(plain("FORAGE_MPI_STATS=1") + " evaluate CPFA_u -d uniform --trials 2 --set duration=10 --json", dir("a"));
  ASSERT_EQ(outcome.exit_code, 0) << outcome.err;
  EXPECT_EQ(outcome.err, "");
}

}  // namespace
