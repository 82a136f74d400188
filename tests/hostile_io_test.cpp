// Issue 32, groups 3, 6, 7 and 8: output that cannot be written is an error
// (never an abort), a directory that cannot be created says why, hostile
// input (a huge plan, a second YAML document, names with control characters
// or of any length, a malformed FORAGE_PROGRESS_SECONDS) is refused before any
// work, the "Continue with" commands can be pasted whatever the directory's
// name, and SIGTERM stops a comparison of any size at once.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "tests/support/forage_process.hpp"

namespace forage {
namespace {

using namespace test_support;
namespace fs = std::filesystem;

const std::string kWorld = " --set robots=6 --set resources=96 --set arena_size=8 --set duration=60 --threads 2";
const std::string kEvolve = "evolve -d uniform" + kWorld + " --set population=6 --set trials=2 --set generations=2 --seed 4";

// Runs `forage ARGUMENTS` with its standard output and standard error as the
// shell redirections `redirections` say ("" for the log).
Result forage_redirected(const std::string& arguments, const std::string& redirections) {
  fs::create_directories(process_directory());
  const fs::path log = process_directory() / "redirected.log";
  const std::string command =
      forage_binary() + " " + arguments + " 2>" + log.string() + " " + redirections;
  const int raw = std::system(command.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_whole_file(log.string())};
}

// -------------------------------------------------------------- group 3

TEST(UnwritableOutput, AStandardOutputThatCannotBeWrittenIsExitOneWithAMessage) {
  // A study not started yet: its status is a table of stages on standard output.
  const fs::path study = scratch("status_study");
  fs::create_directories(study);
  write_file_atomically((study / "reproduce.yaml").string(), "# a study not started\nscale: tiny\nseed: 3\n");
  for (const std::string& command :
       {std::string("argos-xml CPFA_u -d uniform"), std::string("evaluate CPFA_u -d uniform --trials 1 --csv -") + kWorld,
        std::string("evaluate CPFA_u -d uniform --trials 1 --json") + kWorld, std::string("--help"),
        "reproduce --status --out " + study.string()}) {
    const Result result = forage_redirected(command, ">/dev/full");
    EXPECT_EQ(result.status, 1) << command << ": " << result.output;
    EXPECT_NE(result.output.find("cannot write the standard output"), std::string::npos) << command << ": "
                                                                                          << result.output;
  }
}

// The exit status of `forage ARGUMENTS` with the shell redirections given.
int status_of(const std::string& arguments) {
  const int raw = std::system((forage_binary() + " " + arguments).c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
}

TEST(UnwritableOutput, AnUnwritableStandardErrorNeverAborts) {
  // Bad input: the message cannot be written, the exit status still says it.
  EXPECT_EQ(status_of("evaluate CPFA_u -d uniform --set robots=banana >/dev/null 2>/dev/full"), 2);
  EXPECT_EQ(status_of("evaluate no_such_strategy -d uniform >/dev/null 2>/dev/full"), 2);
  // Both streams full.
  EXPECT_EQ(status_of("argos-xml CPFA_u -d uniform >/dev/full 2>/dev/full"), 1);
}

TEST(UnwritableOutput, ADirectoryThatCannotBeCreatedSaysWhy) {
  const fs::path file = scratch("a_file");
  write_file_atomically(file.string(), "x\n");
  const Result result = forage(kEvolve + " --out " + (file / "run").string());
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("Not a directory"), std::string::npos) << result.output;
  EXPECT_EQ(result.output.find("no such directory"), std::string::npos) << result.output;
}

// -------------------------------------------------------------- group 6

TEST(HostileInput, APlanWhoseStoredResultsExceedTheMemoryLimitIsRefusedBeforeItsPlanIsWritten) {
  const fs::path dir = scratch("huge_plan");
  // 35 million trials (7 algorithms x 5 distributions x 1e6) need about 29 GB
  // stored; the trials themselves (one per thread) fit in far less than 8 GB.
  ::setenv("FORAGE_MEMORY_LIMIT", "8G", 1);
  const Result direct = forage("compare --out " + dir.string() + " --runs 1000000 --set duration=60 --threads 1");
  ::unsetenv("FORAGE_MEMORY_LIMIT");
  EXPECT_EQ(direct.status, 2) << direct.output;
  EXPECT_NE(direct.output.find("stored trial results"), std::string::npos) << direct.output;
  EXPECT_FALSE(fs::exists(dir)) << "the plan was written";
}

// The estimate against a measurement: this plan's 200,000 trials of 60 s
// peaked at 347 MB resident (docs/commands.md gives the command), so under a
// 300 MB limit it must be refused before anything is written. (The estimate
// of 736 bytes a trial that left out the report let it through.)
TEST(HostileInput, APlanMeasuredToNeedMoreThanTheLimitIsRefused) {
  const fs::path dir = scratch("measured_plan");
  ::setenv("FORAGE_MEMORY_LIMIT", "300M", 1);
  const Result result = forage("compare --out " + dir.string() +
                               " --runs 100000 --distributions uniform --algorithms CPFA_u,DDSA --set duration=60"
                               " --set robots=2 --set resources=16 --set arena_size=4 --threads 2");
  ::unsetenv("FORAGE_MEMORY_LIMIT");
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("stored trial results"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(dir)) << "the plan was written";
}

TEST(HostileInput, ASecondYamlDocumentIsRefusedWithItsLine) {
  const fs::path scenario = scratch("two_documents.yaml");
  write_file_atomically(scenario.string(), "robots: 6\n---\nrobots: 60\n");
  const Result result = forage("evaluate CPFA_u -d uniform --trials 1 --scenario " + scenario.string() + kWorld);
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("two_documents.yaml:2"), std::string::npos) << result.output;  // the line of its ---
  EXPECT_NE(result.output.find("second YAML document"), std::string::npos) << result.output;
}

TEST(HostileInput, AStrategyNameThatCouldBreakALineOrMisleadAReaderIsRefused) {
  const std::string shipped = read_whole_file(std::string(FORAGE_SOURCE_DIR) + "/params/CPFA_u.yaml");
  const std::string original_line = "name: CPFA_u";
  ASSERT_NE(shipped.find(original_line), std::string::npos);
  for (const std::string& name : {std::string("\"CPFA\\nalgorithm,x\""), std::string("\"CPFA\\0u\""),
                                  std::string("\"CPFA\\u202Eu\""), std::string(500, 'x')}) {
    std::string text = shipped;
    text.replace(text.find(original_line), original_line.size(), "name: " + name);
    const fs::path file = scratch("hostile_name.yaml");
    write_file_atomically(file.string(), text);
    const Result result = forage("evaluate " + file.string() + " -d uniform --trials 1" + kWorld);
    EXPECT_EQ(result.status, 2) << name.substr(0, 40) << ": " << result.output;
    EXPECT_NE(result.output.find("hostile_name.yaml"), std::string::npos) << result.output;
  }
}

TEST(HostileInput, AMalformedProgressIntervalIsRefused) {
  for (const std::string value : {"nan", "-1", "inf", "5s", ""}) {
    ::setenv("FORAGE_PROGRESS_SECONDS", value.c_str(), 1);
    EXPECT_EQ(status_of("evaluate CPFA_u -d uniform --trials 1" + kWorld + " >/dev/null 2>&1"), 2)
        << "FORAGE_PROGRESS_SECONDS=" << value;
    ::unsetenv("FORAGE_PROGRESS_SECONDS");
  }
}

// -------------------------------------------------------------- group 7

TEST(HostilePaths, ExportRefusesNamesThatAreNoSafeFileNameBeforeAnyWork) {
  const fs::path run = scratch("export_run");
  ASSERT_EQ(forage(kEvolve + " --out " + run.string()).status, 0);
  const fs::path library = scratch("export_library");
  fs::create_directories(library);
  for (const std::string& name : {std::string("."), std::string(".."), std::string("-rf"), std::string("a b"),
                                  std::string("a/b"), std::string(300, 'n')}) {
    const Result result = forage("export " + run.string() + " --name '" + name + "' --to " +
                                 (library / "out.yaml").string() + " 2>&1");
    EXPECT_EQ(result.status, 2) << name.substr(0, 20) << ": " << result.output;
    EXPECT_NE(result.output.find("--name"), std::string::npos) << result.output;
  }
  EXPECT_TRUE(fs::is_empty(library));
}

TEST(HostilePaths, CalibrateRefusesALongNameBeforeTheCalibration) {
  const fs::path dir = scratch("calibrate_long_name");
  const Result result = forage("calibrate adma --out " + dir.string() + " --name " + std::string(300, 'n') + kWorld);
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("--name"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(dir));
}

// The interrupted evolve's "Continue with" line, pasted into a shell, names
// the directory even with spaces and quotes in it.
TEST(HostilePaths, TheContinueWithCommandOfADirectoryWithSpacesCanBePasted) {
  const fs::path dir = scratch("run with 'spaces'");
  const fs::path log = process_directory() / "continue.log";
  const std::string quoted_dir = "'" + std::string(process_directory() / "run with '\\''spaces'\\''") + "'";
  // kWorld with 600 s trials (a setting is given once).
  const pid_t pid = spawn("evolve -d uniform --out " + quoted_dir +
                              " --set robots=6 --set resources=96 --set arena_size=8 --threads 2"
                              " --set duration=600 --set population=400 --set trials=2 --set generations=50 --seed 4",
                          log);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  while (!fs::exists(dir / "checkpoint.bin") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGTERM);
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 130);
  const std::string output = read_whole_file(log.string());
  const std::string mark = "Continue with: ";
  const std::size_t at = output.find(mark);
  ASSERT_NE(at, std::string::npos) << output;
  const std::string pasted = output.substr(at + mark.size(), output.find('\n', at) - at - mark.size());
  ASSERT_EQ(pasted.rfind("forage resume ", 0), 0u) << pasted;
  // What the shell makes of the pasted words: exactly the directory.
  const fs::path echoed = process_directory() / "echoed.txt";
  const std::string shell = "printf %s " + pasted.substr(std::string("forage resume ").size()) + " > " + echoed.string();
  ASSERT_EQ(std::system(shell.c_str()), 0);
  EXPECT_EQ(read_whole_file(echoed.string()), dir.string());
}

// -------------------------------------------------------------- group 8

// Every algorithm on every distribution (7 x 5): 3.5 million trials, whose
// layout alone took 14 s to give way to the signal (a plan of 200,000 was
// quick enough before too). The memory limit is raised so that a small
// machine lets the plan start: it is stopped long before its results fill.
TEST(Signals, SigtermStopsAComparisonOfAHundredThousandRunsWithinASecond) {
  const fs::path dir = scratch("big_compare");
  const fs::path log = process_directory() / "big_compare.log";
  ::setenv("FORAGE_MEMORY_LIMIT", "64G", 1);
  const pid_t pid = spawn("compare --out " + dir.string() +
                              " --runs 100000 --set duration=60 --set robots=6 --set resources=96 --set arena_size=8"
                              " --threads 2",
                          log);
  ::unsetenv("FORAGE_MEMORY_LIMIT");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  while (!fs::exists(dir / "compare_plan.json") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the plan laid out, trials to come
  const auto sent = std::chrono::steady_clock::now();
  ::kill(pid, SIGTERM);
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  ASSERT_TRUE(WIFEXITED(raw)) << read_whole_file(log.string());
  EXPECT_EQ(WEXITSTATUS(raw), 130) << read_whole_file(log.string());
  EXPECT_LT(seconds, 1.0);
}

}  // namespace
}  // namespace forage
