// Issue 32, groups 1 and 2: a run directory's states (docs/outputs.md, "Run
// directory states"). evolve, calibrate and reproduce are killed (or meet a
// full disk) at every file they create, through the FORAGE_FAIL_AT_CREATE hook
// of core/atomic_file.cpp, and the same command then continues each to the
// files of the uninterrupted run, leaving no temporary file behind; a lock
// that is a symbolic link is refused and its target left alone.
#include <stdlib.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "core/run_directory.hpp"
#include "tests/support/forage_process.hpp"

namespace forage {
namespace {

using namespace test_support;
namespace fs = std::filesystem;

const std::string kWorld = " --set robots=6 --set resources=96 --set arena_size=8 --set duration=60 --threads 2";
const std::string kEvolve = "evolve -d uniform" + kWorld + " --set population=6 --set trials=2 --set generations=3 --seed 4";
const std::string kCalibrate = "calibrate adma" + kWorld +
                               " --set population=4 --set generations=2 --set elites=1 --set calibration_runs=1"
                               " --set validation_runs=2 --set calibration_finalists=1";

std::vector<std::string> temporary_files(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (is_temporary_file_name(entry.path().filename().string())) found.push_back(entry.path().string());
  return found;
}

std::string file_text(const fs::path& path) { return fs::exists(path) ? read_whole_file(path.string()) : "(missing)"; }

// FORAGE_FAIL_AT_CREATE for the forage processes started while it lives.
struct FaultAt {
  explicit FaultAt(const std::string& value) { ::setenv("FORAGE_FAIL_AT_CREATE", value.c_str(), 1); }
  ~FaultAt() { ::unsetenv("FORAGE_FAIL_AT_CREATE"); }
};

// Runs `command` with the Nth file it creates failing (`fault` "" for a kill
// -9 there, ":full" for a full disk), for N = 1, 2, ... until a run creates
// fewer than N files; after each failure the same command, without the fault,
// must finish with `results` as the uninterrupted run left them and no
// temporary file in `dir`. Returns how many creation points were tried.
int fail_at_every_creation(const std::string& command, const fs::path& dir, const std::vector<std::string>& results,
                           const std::string& fault) {
  fs::remove_all(dir);
  const Result reference = forage(command);
  EXPECT_EQ(reference.status, 0) << reference.output;
  std::vector<std::string> expected;
  for (const auto& file : results) expected.push_back(file_text(dir / file));
  int points = 0;
  for (int n = 1; n < 300; ++n) {
    fs::remove_all(dir);
    Result failed;
    {
      const FaultAt at(std::to_string(n) + fault);
      failed = forage(command);
    }
    if (failed.status == 0) break;  // it creates fewer than n files: every point was tried
    ++points;
    // The shell reports a SIGKILL as 128 + 9.
    EXPECT_EQ(failed.status, fault.empty() ? 128 + 9 : 1) << "point " << n << ": " << failed.output;
    const Result continued = forage(command);
    EXPECT_EQ(continued.status, 0) << "point " << n << ": the same command did not continue it:\n" << continued.output;
    for (std::size_t k = 0; k < results.size(); ++k)
      EXPECT_EQ(file_text(dir / results[k]), expected[k]) << "point " << n << ": " << results[k] << " differs";
    EXPECT_EQ(temporary_files(dir), std::vector<std::string>{}) << "point " << n;
    if (::testing::Test::HasFailure()) break;  // one point's failure says enough
  }
  std::cout << command.substr(0, command.find(' ')) << (fault.empty() ? " killed" : " on a full disk") << " at "
            << points << " file creation points, each continued\n";
  return points;
}

TEST(RunDirectoryStates, EvolveKilledAtEveryFileCreationContinuesWithTheSameCommand) {
  const fs::path dir = scratch("evolve_kill");
  const int points = fail_at_every_creation(kEvolve + " --out " + dir.string(), dir, {"best.yaml", "rescored.csv"}, "");
  EXPECT_GE(points, 8);  // config, checkpoints, history, best, rescored...
}

TEST(RunDirectoryStates, EvolveOnAFullDiskAtEveryFileCreationContinuesWithTheSameCommand) {
  const fs::path dir = scratch("evolve_full");
  const int points =
      fail_at_every_creation(kEvolve + " --out " + dir.string(), dir, {"best.yaml", "rescored.csv"}, ":full");
  EXPECT_GE(points, 8);
}

TEST(RunDirectoryStates, CalibrateKilledAtEveryFileCreationContinuesWithTheSameCommand) {
  const fs::path dir = scratch("calibrate_kill");
  const int points = fail_at_every_creation(kCalibrate + " --out " + dir.string(), dir,
                                            {"ADMA_calibrated.yaml", "calibration.csv", "candidates.csv"}, "");
  EXPECT_GE(points, 6);
}

// `forage resume` of a run killed before its first checkpoint starts it from
// its config.yaml; today it said "no checkpoint.bin" and sent the user away.
TEST(RunDirectoryStates, ResumeOfARunKilledBeforeItsFirstCheckpointStartsItFromItsConfiguration) {
  const fs::path dir = scratch("evolve_resume_started");
  ASSERT_EQ(forage(kEvolve + " --out " + dir.string()).status, 0);
  const std::string expected = file_text(dir / "best.yaml");
  fs::remove_all(dir);
  {
    const FaultAt at("2");  // config.yaml is written, the first checkpoint.bin is not
    ASSERT_EQ(forage(kEvolve + " --out " + dir.string()).status, 128 + 9);
  }
  ASSERT_TRUE(fs::exists(dir / "config.yaml"));
  ASSERT_FALSE(fs::exists(dir / "checkpoint.bin"));
  const Result resumed = forage("resume " + dir.string() + " --threads 2");
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_EQ(file_text(dir / "best.yaml"), expected);
}

// A directory holding a file of the user's is still refused (nothing removed).
TEST(RunDirectoryStates, ADirectoryHoldingOtherFilesIsStillRefused) {
  const fs::path dir = scratch("evolve_foreign");
  fs::create_directories(dir);
  write_file_atomically((dir / "notes.txt").string(), "mine\n");
  write_file_atomically((dir / "config.yaml").string(), "mine too\n");
  const Result result = forage(kEvolve + " --out " + dir.string());
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_EQ(file_text(dir / "notes.txt"), "mine\n");
  EXPECT_EQ(file_text(dir / "config.yaml"), "mine too\n");
}

// The study: run after run dies at its 1st, 2nd, ... 64th file creation, again
// and again (a restart redoes a few writes, then a kill falls at a later one;
// up to 64 so that a stage writing dozens of files, a comparison's report,
// can finish), until the study finishes; its report must be the
// uninterrupted one's.
TEST(RunDirectoryStates, ReproduceKilledAtFileCreationsAlongTheWholeStudyFinishesToTheSameReport) {
  const fs::path whole = scratch("study_whole"), killed = scratch("study_killed");
  const std::string arguments = " --scale tiny --seed 3 --threads 2";
  ASSERT_EQ(forage("reproduce --out " + whole.string() + arguments).status, 0);
  const auto numbers = [&](const fs::path& dir) {
    std::string report = file_text(dir / "report.md");
    report = report.substr(0, report.find("## Cost"));
    for (std::size_t at; (at = report.find(dir.string())) != std::string::npos;) report.replace(at, dir.string().size(), "DIR");
    return report;
  };
  int kills = 0;
  Result last;
  for (; kills < 3000; ++kills) {
    const FaultAt at(std::to_string(1 + kills % 64));
    last = forage("reproduce --out " + killed.string() + arguments);
    if (last.status != 128 + 9) break;
  }
  EXPECT_EQ(last.status, 0) << last.output;
  EXPECT_GT(kills, 20);
  std::cout << "reproduce killed " << kills << " times at file creations, then finished\n";
  EXPECT_EQ(numbers(killed), numbers(whole));
  EXPECT_EQ(temporary_files(killed), std::vector<std::string>{});
}

// Group 2: `ln -s outside.txt run/.forage.lock; forage resume run` took over
// the "lock" and emptied outside.txt.
TEST(RunDirectoryStates, ALockThatIsASymbolicLinkIsRefusedAndItsTargetLeftAlone) {
  const fs::path dir = scratch("symlink_lock");
  ASSERT_EQ(forage(kEvolve + " --out " + dir.string()).status, 0);
  const fs::path outside = process_directory() / "outside.txt";
  write_file_atomically(outside.string(), "a file outside the run\n");
  fs::remove(dir / ".forage.lock");
  fs::create_symlink(outside, dir / ".forage.lock");
  const Result resumed = forage("resume " + dir.string() + " --generations 4 --threads 2");
  EXPECT_EQ(resumed.status, 2) << resumed.output;
  EXPECT_NE(resumed.output.find("symbolic link"), std::string::npos) << resumed.output;
  EXPECT_EQ(file_text(outside), "a file outside the run\n");
  // A dangling link is refused too, and nothing is created at its target.
  const fs::path fresh = scratch("symlink_lock_dangling");
  fs::create_directories(fresh);
  fs::create_symlink(process_directory() / "nowhere.txt", fresh / ".forage.lock");
  const Result started = forage(kEvolve + " --out " + fresh.string());
  EXPECT_EQ(started.status, 2) << started.output;
  EXPECT_FALSE(fs::exists(process_directory() / "nowhere.txt"));
}

}  // namespace
}  // namespace forage
