// forage calibrate and forage reproduce on a tiny scenario, through the
// command line: calibration keeps or improves its objective and writes an
// ADMA file that forage evaluate runs to the figures it reports; both resume
// after kill -9 to exactly the numbers of an uninterrupted run; bad input is
// refused with exit status 2.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "core/random.hpp"
#include "experiments/adma_calibration.hpp"
#include "sim/strategy.hpp"
#include "tests/support/csv_rows.hpp"
#include "tests/support/forage_process.hpp"

namespace forage {
namespace {

using namespace test_support;

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A file's lines that are not '#' provenance (which names the directory).
std::string without_comments(const fs::path& path) {
  std::istringstream lines(read_whole_file(path.string()));
  std::string text, line;
  while (std::getline(lines, line))
    if (line.rfind("#", 0) != 0) text += line + "\n";
  return text;
}

std::vector<std::vector<std::string>> csv_rows(const fs::path& path) {
  return test_support::csv_rows(read_whole_file(path.string()));
}

std::size_t column(const std::vector<std::vector<std::string>>& rows, const std::string& name) {
  for (std::size_t i = 0; i < rows.at(0).size(); ++i)
    if (rows[0][i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

const std::string kTiny = " --set robots=6 --set duration=60 --set arena_size=8 --set resources=96";
// Without the calibration and validation runs, for tests that give their own (a setting is given once).
const std::string kTinyCalibrationGa = kTiny +
                                       " --set population=4 --set generations=3 --set elites=1"
                                       " --set calibration_finalists=1 --threads 2";
const std::string kTinyCalibration = kTinyCalibrationGa + " --set calibration_runs=1 --set validation_runs=3";

TEST(Calibrate, KeepsOrImprovesItsObjectiveAndWritesAnAdmaFileEvaluateReproduces) {
  const fs::path dir = scratch("calibrated");
  const Result run = forage("calibrate adma --out " + dir.string() + kTinyCalibration);
  ASSERT_EQ(run.status, 0) << run.output;

  const auto candidates = csv_rows(dir / "candidates.csv");
  ASSERT_GE(candidates.size(), 3u);  // header, the starting thresholds, at least one generation's best
  const std::size_t objective = column(candidates, "objective"), chosen = column(candidates, "chosen");
  EXPECT_EQ(candidates[1][1], "starting thresholds");
  double chosen_objective = -1.0;
  for (std::size_t row = 1; row < candidates.size(); ++row) {
    if (candidates[row][chosen] == "1") chosen_objective = std::stod(candidates[row][objective]);
  }
  ASSERT_GE(chosen_objective, 0.0) << "no candidate chosen";
  // The chosen one is the best re-scored objective, the starting thresholds' included.
  for (std::size_t row = 1; row < candidates.size(); ++row)
    EXPECT_LE(std::stod(candidates[row][objective]), chosen_objective) << "candidate " << row;
  EXPECT_GE(chosen_objective, std::stod(candidates[1][objective]));

  // The calibrated file: an ADMA strategy with the chosen thresholds, over the published CPFA_u and CPFA_c.
  const fs::path file = dir / "ADMA_calibrated.yaml";
  const auto loaded = sim::load_strategy(file.string());
  ASSERT_TRUE(std::holds_alternative<sim::AdmaSettings>(loaded.strategy));
  const auto& adma = std::get<sim::AdmaSettings>(loaded.strategy);
  const auto published = std::get<sim::CpfaParameters>(
      sim::load_strategy(std::string(FORAGE_SOURCE_DIR) + "/params/CPFA_u.yaml").strategy);
  EXPECT_EQ(sim::to_vector(adma.uniform_strategy), sim::to_vector(published));
  EXPECT_NE(read_whole_file(file.string()).find("# forage "), std::string::npos) << "no provenance";

  // forage evaluate runs it, on the validation seeds, to the mean calibration.csv reports.
  const auto calibration = csv_rows(dir / "calibration.csv");
  // ADMA's uniform-strategy decisions have the per-run column's name in every file (issue 33, cut 8:
  // they were uniform_choices here and cpfa_u_choices in a comparison's summary.json).
  for (const char* name : {"uniform_strategy_choices", "decisions", "uniform_strategy_share",
                           "uniform_strategy_share_ci95_low", "uniform_strategy_share_ci95_high"})
    column(calibration, name);
  column(candidates, "uniform_strategy_share_uniform");
  // And the thresholds have history.csv's gene names in every file (they were theta_1 there and
  // pickup_threshold here).
  const auto history = csv_rows(dir / "history.csv");
  ASSERT_FALSE(history.empty());
  for (const char* gene : {"theta_1", "theta_2"}) {
    EXPECT_NE(std::find(history[0].begin(), history[0].end(), gene), history[0].end()) << gene;
    column(candidates, gene);
    column(calibration, gene);
  }
  std::string reported;
  for (const auto& row : calibration)
    if (row[0] == "calibrated" && row[column(calibration, "distribution")] == "uniform") {
      reported = row[column(calibration, "adma_mean")];
      EXPECT_EQ(std::stod(row[column(calibration, "theta_1")]), adma.pickup_threshold);
      EXPECT_EQ(std::stod(row[column(calibration, "theta_2")]), adma.nest_threshold);
    }
  ASSERT_FALSE(reported.empty());
  const std::uint64_t seed = derive_seed(derive_seed(1, experiments::kValidationStream), 0);  // uniform = index 0
  const fs::path trials = dir / "trials.csv";
  const Result evaluated = forage("evaluate " + file.string() + " -d uniform --trials 3 --seed " + std::to_string(seed) +
                                  " --csv " + trials.string() + kTiny);
  ASSERT_EQ(evaluated.status, 0) << evaluated.output;
  const auto rows = csv_rows(trials);
  double sum = 0.0;
  for (std::size_t row = 1; row < rows.size(); ++row) sum += std::stod(rows[row][column(rows, "delivered")]);
  EXPECT_DOUBLE_EQ(sum / 3.0, std::stod(reported));

  // The same command again: complete, nothing run, nothing changed.
  const std::string before = read_whole_file(file.string());
  const Result again = forage("calibrate adma --out " + dir.string() + kTinyCalibration);
  EXPECT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("already holds this calibration"), std::string::npos) << again.output;
  EXPECT_EQ(read_whole_file(file.string()), before);
}

TEST(Calibrate, KilledAndRestartedGivesTheFilesOfAnUninterruptedRun) {
  const fs::path whole = scratch("whole"), killed = scratch("killed");
  ASSERT_EQ(forage("calibrate adma --out " + whole.string() + kTinyCalibration).status, 0);
  const bool was_killed = kill_when("calibrate adma --out " + killed.string() + kTinyCalibration,
                                    [&] { return fs::exists(killed / "history.csv"); });
  const Result resumed = forage("calibrate adma --out " + killed.string() + kTinyCalibration);
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  if (was_killed) {
    EXPECT_NE(resumed.output.find("Resumed after generation"), std::string::npos) << resumed.output;
  }
  for (const char* name : {"history.csv", "candidates.csv", "calibration.csv", "ADMA_calibrated.yaml", "report.md"}) {
    std::string expected = without_comments(whole / name), got = without_comments(killed / name);
    if (std::string(name) == "history.csv") {  // its wall-clock columns differ
      expected = history_without_clock(expected);
      got = history_without_clock(got);
    }
    EXPECT_EQ(got, expected) << name;
  }
}

TEST(Calibrate, RefusesBadInput) {
  const fs::path dir = scratch("bad");
  Result result = forage("calibrate CPFA_u --out " + dir.string() + kTinyCalibration);
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("is not adma"), std::string::npos) << result.output;
  result = forage("calibrate adma --out " + dir.string() + kTinyCalibrationGa + " --set calibration_runs=0 --set validation_runs=3");
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("calibration_runs"), std::string::npos) << result.output;
  result = forage("calibrate adma --out " + dir.string() + kTinyCalibration + " --specialists ddsa");
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_FALSE(fs::exists(dir)) << "a refused calibration wrote something";
  // A directory holding another calibration is not overwritten.
  ASSERT_EQ(forage("calibrate adma --out " + dir.string() + kTinyCalibration).status, 0);
  const std::string before = read_whole_file((dir / "ADMA_calibrated.yaml").string());
  result = forage("calibrate adma --out " + dir.string() + kTinyCalibrationGa + " --set calibration_runs=1 --set validation_runs=4");
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("validation_runs: 3 -> 4"), std::string::npos) << result.output;
  EXPECT_EQ(read_whole_file((dir / "ADMA_calibrated.yaml").string()), before);
}

// The first "(study: P% of N trials done, ETA ...)" of a reproduce run's output.
struct StudyProgress {
  int percent = -1;
  long trials = -1;
};
StudyProgress first_study_progress(const std::string& output) {
  std::smatch match;
  if (!std::regex_search(output, match, std::regex(R"(\(study: ([0-9]+)% of ([0-9,]+) trials done, ETA)"))) return {};
  std::string digits = match[2].str();
  std::erase(digits, ',');
  return {std::stoi(match[1].str()), std::stol(digits)};
}

// Every file under `dir` with its content, in path order.
std::string directory_snapshot(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.is_regular_file()) files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  std::string snapshot;
  for (const auto& file : files) snapshot += file + "\n" + read_whole_file(file) + "\n";
  return snapshot;
}

// report.md without its Cost section (wall times, the one part that differs).
std::string report_numbers(const fs::path& dir) {
  const std::string report = read_whole_file((dir / "report.md").string());
  return report.substr(0, report.find("## Cost"));
}

TEST(Reproduce, RunsEndToEndAndResumesAfterKillMinus9ToTheSameReport) {
  const fs::path whole = scratch("study"), killed = scratch("study_killed");
  const std::string arguments = " --scale tiny --seed 3 --threads 2";
  const Result run = forage("reproduce --out " + whole.string() + arguments);
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("stage 1/13: evolve CPFA_u on uniform"), std::string::npos) << run.output;
  // Each stage's announcement gives the whole study's share done and its ETA.
  const StudyProgress fresh = first_study_progress(run.output);
  EXPECT_EQ(fresh.percent, 0) << run.output;
  EXPECT_GT(fresh.trials, 0) << run.output;
  EXPECT_NE(run.output.find(fmt::format("stage 13/13: write report.md (study: 100% of {} trials done, ETA 0 s)",
                                        fresh.trials)),
            std::string::npos)
      << run.output;
  for (const char* name : {"library/CPFA_u.yaml", "library/CPFA_m.yaml", "library/ADMA.yaml",
                           "calibrate/evolved/ADMA_calibrated.yaml", "calibrate/published/ADMA_calibrated.yaml",
                           "compare/evolved/summary.json", "compare/published/summary.json", "report.md",
                           "calibrate/paper-evolved/ADMA_paper.yaml", "calibrate/paper-published/ADMA_paper.yaml",
                           "library/ADMA_paper.yaml"})
    EXPECT_TRUE(fs::exists(whole / name)) << name;
  // ADMA_paper is fitted to the paper's shares, over the library's own CPFA_u and CPFA_c.
  EXPECT_NE(read_whole_file((whole / "calibrate/paper-evolved/report.md").string()).find("Fit to the paper's Figure 2"),
            std::string::npos);
  const auto paper = std::get<sim::AdmaSettings>(sim::load_strategy((whole / "library/ADMA_paper.yaml").string()).strategy);
  EXPECT_EQ(fs::canonical(paper.uniform_strategy_file), fs::canonical(whole / "library/CPFA_u.yaml"));
  // library/ is the whole evolved library: the calibrated ADMA beside the sets it runs.
  const auto calibrated = sim::load_strategy((whole / "library/ADMA_calibrated.yaml").string());
  const auto& calibrated_adma = std::get<sim::AdmaSettings>(calibrated.strategy);
  EXPECT_EQ(fs::canonical(calibrated_adma.uniform_strategy_file), fs::canonical(whole / "library/CPFA_u.yaml"));
  EXPECT_EQ(fs::canonical(calibrated_adma.clustered_strategy_file), fs::canonical(whole / "library/CPFA_c.yaml"));
  const auto reference = sim::load_strategy((whole / "calibrate/evolved/ADMA_calibrated.yaml").string());
  const auto& reference_adma = std::get<sim::AdmaSettings>(reference.strategy);
  EXPECT_EQ(calibrated_adma.pickup_threshold, reference_adma.pickup_threshold);
  EXPECT_EQ(calibrated_adma.nest_threshold, reference_adma.nest_threshold);
  const auto evolved = sim::load_strategy((whole / "library/CPFA_c.yaml").string());
  ASSERT_TRUE(evolved.provenance.has_value());
  EXPECT_EQ(evolved.provenance->distribution, "clustered");
  EXPECT_FALSE(evolved.provenance->rescored_mean.empty());
  const std::string report = report_numbers(whole);
  for (const char* section : {"## Evolution", "## Evolved and published parameters", "## Calibration", "## Comparisons",
                              "## Flexibility"})
    EXPECT_NE(report.find(section), std::string::npos) << section;

  // The Cost section: every GA stage with its own clock over all sessions, the others without.
  const std::string whole_report = read_whole_file((whole / "report.md").string());
  const std::string cost = whole_report.substr(whole_report.find("## Cost"));
  for (const char* stage : {"evolve CPFA_u on uniform", "evolve CPFA_m on mystery", "calibrate ADMA on the evolved library",
                            "calibrate ADMA on the published library", "export the evolved library",
                            "compare every algorithm with the published library"}) {
    const std::size_t row = cost.find(std::string("| ") + stage + " | ");
    ASSERT_NE(row, std::string::npos) << stage << "\n" << cost;
    // "| stage | last session | all sessions |": the cell between the last two bars, unpadded.
    const std::string line = cost.substr(row, cost.find('\n', row) - row);
    const std::size_t last_bar = line.rfind('|'), bar_before = line.rfind('|', last_bar - 1);
    std::string ga_seconds = line.substr(bar_before + 1, last_bar - bar_before - 1);
    ga_seconds.erase(0, ga_seconds.find_first_not_of(' '));
    ga_seconds.erase(ga_seconds.find_last_not_of(' ') + 1);
    const bool ga_stage = std::string(stage).starts_with("evolve") || std::string(stage).starts_with("calibrate");
    if (ga_stage) {
      char* end = nullptr;
      EXPECT_GE(std::strtod(ga_seconds.c_str(), &end), 0.0) << line;
      EXPECT_TRUE(end != ga_seconds.c_str() && *end == '\0') << "not a number of seconds: " << line;
    } else {
      EXPECT_EQ(ga_seconds, "") << line;
    }
  }

  // Killed during an evolution, then during the calibration, then during a comparison, then finished.
  kill_when("reproduce --out " + killed.string() + arguments,
            [&] { return fs::exists(killed / "evolve/clustered/checkpoint.bin"); });
  kill_when("reproduce --out " + killed.string() + arguments,
            [&] { return fs::exists(killed / "calibrate/evolved/history.csv"); });
  kill_when("reproduce --out " + killed.string() + arguments,
            [&] { return fs::exists(killed / "compare/evolved/compare_plan.json"); });
  // --status reads the killed study and changes nothing.
  const std::string files_before = directory_snapshot(killed);
  const Result status = forage("reproduce --out " + killed.string() + " --status");
  ASSERT_EQ(status.status, 0) << status.output;
  EXPECT_EQ(directory_snapshot(killed), files_before) << "--status changed the study";
  EXPECT_NE(status.output.find("(tiny scale, seed 3)"), std::string::npos) << status.output;
  for (const char* line : {R"(\n +1  evolve CPFA_u on uniform +done: generation 2/2, GA clock [0-9])",
                           R"(\n +6  export the evolved library +done\n)",
                           R"(\n +8  calibrate ADMA on the published library +done: generation 2/2)",
                           R"(\n +10  fit ADMA_paper to the paper's CPFA_u shares on the published library +done: generation 2/2)",
                           R"(\n +11  compare every algorithm with the evolved library +in progress\n)",
                           R"(\n +12  compare every algorithm with the published library +not started\n)",
                           R"(\n +13  write report.md +not started\n)"})
    EXPECT_TRUE(std::regex_search(status.output, std::regex(line))) << line << "\n" << status.output;
  std::smatch share;
  ASSERT_TRUE(std::regex_search(status.output, share, std::regex(R"(Trials: [0-9,]+ of ([0-9,]+) done \(([0-9]+)%\))")))
      << status.output;
  EXPECT_GT(std::stoi(share[2].str()), 50) << status.output;
  EXPECT_LT(std::stoi(share[2].str()), 100) << status.output;
  EXPECT_NE(status.output.find("ETA "), std::string::npos) << status.output;

  const Result resumed = forage("reproduce --out " + killed.string() + arguments);
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  // The same study's trials, the killed sessions' share counted as done.
  const StudyProgress later = first_study_progress(resumed.output);
  EXPECT_EQ(later.trials, fresh.trials) << resumed.output;
  EXPECT_GT(later.percent, 50) << resumed.output;
  EXPECT_EQ(report_numbers(killed), report);

  // Four sessions, the three killed and the last, each with its build and first stage.
  const std::string sessions = read_whole_file((killed / "sessions.csv").string());
  std::vector<std::string> rows;
  for (std::size_t at = sessions.find('\n') + 1; at < sessions.size(); at = sessions.find('\n', at) + 1)
    if (sessions[at] != '#') rows.push_back(sessions.substr(at, sessions.find('\n', at) - at));  // not the rows hash
  ASSERT_EQ(rows.size(), 4u) << sessions;
  const std::string version = forage("--version").output;
  const std::size_t commit_at = version.find("commit ") + 7;
  const std::string commit = version.substr(commit_at, version.find(')', commit_at) - commit_at);
  EXPECT_TRUE(std::regex_search(rows[0], std::regex("^20[0-9]{2}-[0-9]{2}-[0-9]{2}T[0-9:]{8}Z,[^,]+," + commit +
                                                    ",the study,evolve CPFA_u on uniform,$")))
      << rows[0];
  for (const auto& row : rows) EXPECT_NE(row.find("," + commit + ",the study,"), std::string::npos) << row;
  EXPECT_NE(rows[3].find(",compare every algorithm with the evolved library,"), std::string::npos) << rows[3];
  const std::string killed_report = read_whole_file((killed / "report.md").string());
  EXPECT_NE(killed_report.find("## Sessions"), std::string::npos);
  EXPECT_NE(killed_report.find(" | the study | compare every algorithm with the evolved library |  |"), std::string::npos)
      << killed_report.substr(killed_report.find("## Sessions"));

  // Finished: the same command again runs nothing.
  const Result again = forage("reproduce --out " + killed.string() + arguments);
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_EQ(read_whole_file((killed / "sessions.csv").string()), sessions) << "a session with nothing to do is no session";
  const Result finished = forage("reproduce --out " + killed.string() + " --status");
  EXPECT_NE(finished.output.find(fmt::format("Trials: {} of {} done (100%)\n", fresh.trials, fresh.trials)),
            std::string::npos)
      << finished.output;
  EXPECT_NE(again.output.find("0 stages run, 12 finished before"), std::string::npos) << again.output;
  EXPECT_EQ(report_numbers(killed), report);

  // Other settings in the same directory are refused, nothing changed.
  const Result other = forage("reproduce --out " + killed.string() + " --scale tiny --seed 4 --threads 2");
  EXPECT_EQ(other.status, 2) << other.output;
  EXPECT_NE(other.output.find("seed: 3 -> 4"), std::string::npos) << other.output;
}

TEST(Reproduce, RefusesBadInput) {
  const fs::path dir = scratch("bad_study");
  Result result = forage("reproduce --out " + dir.string() + " --scale huge");
  EXPECT_NE(result.status, 0) << result.output;
  EXPECT_FALSE(fs::exists(dir));
  // Issue 33, cut 10: --status before a study starts showed only "holds no study"; it shows the plan
  // at the scale and seed given, with an ETA, and creates nothing.
  result = forage("reproduce --out " + dir.string() + " --status --scale tiny --seed 3 --threads 2");
  EXPECT_EQ(result.status, 0) << result.output;
  for (const std::string& expected : std::vector<std::string>{dir.string() + " not started: the plan at tiny scale, seed 3",
                                     "  1  evolve CPFA_u on uniform", "not started", "Trials: 0 of ",
                                     "; ETA about ", " on 2 threads (one trial of its scenario took "})
    EXPECT_NE(result.output.find(expected), std::string::npos) << expected << "\n" << result.output;
  EXPECT_FALSE(fs::exists(dir)) << "--status created the directory";
  fs::create_directories(dir);
  write_file_atomically((dir / "notes.txt").string(), "mine\n");
  result = forage("reproduce --out " + dir.string() + " --scale tiny");
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("holds no study"), std::string::npos) << result.output;
  EXPECT_EQ(read_whole_file((dir / "notes.txt").string()), "mine\n");
}

TEST(Reproduce, EvolutionsRunAtOnceAsSeparateProcessesThenTheRestGiveTheSameReport) {
  const fs::path whole = scratch("study_whole"), split = scratch("study_split");
  const std::string arguments = " --scale tiny --seed 5 --threads 1";
  ASSERT_EQ(forage("reproduce --out " + whole.string() + arguments).status, 0);
  // The five evolutions at once on one new directory, as a job array's tasks.
  std::vector<pid_t> tasks;
  for (const char* distribution : {"uniform", "clustered", "powerlaw", "jumble", "mystery"})
    tasks.push_back(spawn("reproduce --out " + split.string() + arguments + " --evolve-only " + distribution,
                          split.string() + "." + distribution + ".log"));
  for (const pid_t task : tasks) {
    int raw = 0;
    ASSERT_EQ(::waitpid(task, &raw, 0), task);
    EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0);
  }
  EXPECT_FALSE(fs::exists(split / "library")) << "an evolution task went on to the next stage";
  const Result rest = forage("reproduce --out " + split.string() + arguments);
  ASSERT_EQ(rest.status, 0) << rest.output;
  EXPECT_NE(rest.output.find("7 stages run, 5 finished before"), std::string::npos) << rest.output;
  EXPECT_EQ(report_numbers(split), report_numbers(whole));
  // Every evolution's time is in stages.csv, none lost to another task's write.
  const std::string stages = read_whole_file((split / "stages.csv").string());
  for (const char* name : {"CPFA_u on uniform", "CPFA_c on clustered", "CPFA_p on powerlaw", "CPFA_j on jumble",
                           "CPFA_m on mystery"})
    EXPECT_NE(stages.find(std::string("evolve ") + name + ","), std::string::npos) << stages;

  const Result bad = forage("reproduce --out " + split.string() + arguments + " --evolve-only everywhere");
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("--evolve-only"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace forage
