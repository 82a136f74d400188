// forage calibrate --objective shares and forage adma-study on a tiny
// scenario, through the command line: the shares objective is the logit
// misfit of the shares the calibration reports, the chosen candidate has the
// best of it, a reading's extra genes are fitted, and the study writes its
// table from its comparisons' runs, resumes to the same table, and refuses
// other settings.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/input_error.hpp"
#include "core/progress_bar.hpp"
#include "experiments/adma_calibration.hpp"
#include "experiments/adma_study.hpp"
#include "experiments/shared_specialist_runs.hpp"
#include "sim/strategy_library.hpp"
#include "tests/support/csv_rows.hpp"
#include "tests/support/forage_process.hpp"

namespace forage {
namespace {

using namespace test_support;
namespace fs = std::filesystem;

const std::string kTiny = " --set robots=6 --set duration=60 --set arena_size=8 --set resources=96";
const std::string kTinyCalibration = kTiny +
                                     " --set population=4 --set generations=2 --set elites=1 --set calibration_runs=1 "
                                     "--set validation_runs=3 --set calibration_finalists=1 --threads 2";

std::vector<std::vector<std::string>> rows_of(const fs::path& path) { return csv_rows(read_whole_file(path.string())); }

std::size_t column(const std::vector<std::vector<std::string>>& rows, const std::string& name) {
  for (std::size_t i = 0; i < rows.at(0).size(); ++i)
    if (rows[0][i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(ShareMisfit, IsTheSquaredLogitDistanceFromThePapersShares) {
  // Exactly the paper's shares, as counts: (u + 1/2) / (n + 1) = share.
  constexpr std::size_t kDecisions = 10'000'000;
  const auto count = [](double share) { return static_cast<std::size_t>(std::llround(share * (kDecisions + 1) - 0.5)); };
  EXPECT_NEAR(experiments::share_misfit({count(0.997), count(0.0896), count(0.2413)}, {kDecisions, kDecisions, kDecisions}),
              0.0, 1e-6);
  // All CPFA_u everywhere: clustered and powerlaw far off.
  const double logit = [](double p) { return std::log(p / (1 - p)); }(0.0896);
  const double misfit = experiments::share_misfit({100, 100, 100}, {100, 100, 100});
  EXPECT_GT(misfit, (std::log(100.5 / 0.5) - logit) * (std::log(100.5 / 0.5) - logit));
  EXPECT_GT(experiments::share_misfit({50, 50, 50}, {100, 100, 100}), experiments::share_misfit({99, 9, 24}, {100, 100, 100}));
}

TEST(ShareMisfit, GenesFollowTheReading) {
  sim::AdmaSettings today;
  EXPECT_EQ(experiments::calibration_genome_spec(today).names(), (std::vector<std::string>{"theta_1", "theta_2"}));
  sim::AdmaSettings gate;
  gate.response = sim::AdmaResponse::gate;
  gate.pickup_radius = 0.5;
  EXPECT_EQ(experiments::calibration_genome_spec(gate).names(),
            (std::vector<std::string>{"theta_1", "theta_2", "c_1", "c_2", "r"}));
  EXPECT_EQ(experiments::calibration_genome_spec(gate).gene(0).high, 1.0);
  sim::AdmaSettings steep;
  steep.response_exponent = 3;
  EXPECT_EQ(experiments::calibration_genome_spec(steep).names(), (std::vector<std::string>{"theta_1", "theta_2", "n"}));
}

TEST(CalibrateShares, ChoosesTheBestFitAndSaysWhetherItReachesFigure2) {
  const fs::path dir = scratch("shares");
  const Result run = forage("calibrate adma --objective shares --out " + dir.string() + kTinyCalibration);
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("Fitted to the paper's CPFA_u shares"), std::string::npos) << run.output;
  const auto rows = rows_of(dir / "candidates.csv");
  ASSERT_GE(rows.size(), 2u);
  double best = -1e300;
  std::size_t chosen = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const double objective = std::stod(rows[r][column(rows, "objective")]);
    const double misfit = std::stod(rows[r][column(rows, "share_misfit")]);
    EXPECT_DOUBLE_EQ(objective, -misfit);
    if (objective > best) best = objective, chosen = r;
  }
  EXPECT_EQ(rows[chosen][column(rows, "chosen")], "1");
  const std::string report = read_whole_file((dir / "report.md").string());
  EXPECT_NE(report.find("## Fit to the paper's Figure 2"), std::string::npos);
  EXPECT_TRUE(report.find("This reading reaches the three shares at once") != std::string::npos ||
              report.find("This reading does not reach the three shares at once") != std::string::npos);
  // Done: the same command runs nothing; the other objective is refused on the same directory.
  EXPECT_NE(forage("calibrate adma --objective shares --out " + dir.string() + kTinyCalibration).output.find("already"),
            std::string::npos);
  const Result other = forage("calibrate adma --out " + dir.string() + kTinyCalibration);
  EXPECT_EQ(other.status, 2) << other.output;
  EXPECT_NE(other.output.find("objective"), std::string::npos) << other.output;
}

TEST(CalibrateShares, FitsAReadingsExponent) {
  const fs::path dir = scratch("shares_steep");
  fs::create_directories(dir.parent_path());
  const fs::path file = dir.parent_path() / "steep.yaml";
  write_file_atomically(file.string(), "algorithm: adma\nuniform_strategy: " + std::string(FORAGE_SOURCE_DIR) +
                                           "/params/CPFA_u.yaml\nclustered_strategy: " + FORAGE_SOURCE_DIR +
                                           "/params/CPFA_c.yaml\nresponse_exponent: 4\n");
  const Result run = forage("calibrate " + file.string() + " --specialists CPFA_u,CPFA_c --objective shares --out " +
                            dir.string() + kTinyCalibration);
  ASSERT_EQ(run.status, 0) << run.output;
  const std::string history = read_whole_file((dir / "history.csv").string());
  EXPECT_NE(history.find("theta_1,theta_2,n"), std::string::npos) << history.substr(0, 600);
  const auto rows = rows_of(dir / "candidates.csv");
  bool moved = false;
  // Issue 33, cut 8: candidates.csv names the genes as history.csv does (it said response_exponent for n).
  for (std::size_t r = 1; r < rows.size(); ++r) moved |= std::stod(rows[r][column(rows, "n")]) != 4.0;
  EXPECT_TRUE(moved) << "no candidate's exponent differs from the file's";
}

// A shares calibration of `adma` on the tiny scenario, its specialists the
// five published sets; `shared` is CalibrateRequest::shared_specialist_runs.
experiments::CalibrateRequest tiny_calibration(const fs::path& directory, const std::string& adma,
                                               const fs::path& shared) {
  experiments::CalibrateRequest request;
  request.directory = directory.string();
  request.name = "ADMA_tiny";
  auto& config = request.config;
  config.objective = experiments::CalibrationObjective::shares;
  config.ga = experiments::default_calibration_ga();
  config.ga.population = 4;
  config.ga.generations = 2;
  config.ga.elites = 1;
  config.ga.seed = 5;
  config.runs = 1;
  config.validation_runs = 3;
  config.finalists = 1;
  config.scenario.robots = 6;
  config.scenario.duration = 60;
  config.scenario.arena_size = 8;
  config.scenario.resources = 96;
  std::vector<sim::FoundStrategy> specialists;
  for (const char* name : {"CPFA_u", "CPFA_c", "CPFA_p", "CPFA_j", "CPFA_m"})
    specialists.push_back(sim::find_strategy(name, std::string(FORAGE_SOURCE_DIR) + "/params", "library"));
  request.inputs = experiments::calibration_inputs(sim::load_found_strategy(adma), std::move(specialists));
  request.provenance.command = "adma_study_test";
  request.threads = 2;
  request.shared_specialist_runs = shared.empty() ? "" : shared.string();
  return request;
}

std::vector<fs::path> blocks_in(const fs::path& directory) {
  std::vector<fs::path> files;
  if (fs::exists(directory))
    for (const auto& entry : fs::directory_iterator(directory)) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string text_of(const fs::path& path) { return read_whole_file(path.string()); }

struct PlanRow {
  std::string state;
  std::int64_t trials = 0, left = 0;
};

std::int64_t whole_number(std::string text) {
  text.erase(std::remove(text.begin(), text.end(), ','), text.end());
  return std::stoll(text);
}

// The stage rows of `forage adma-study --dry-run`'s table: NAME  STATE  TRIALS  LEFT.
std::map<std::string, PlanRow> plan_rows(const std::string& output) {
  std::map<std::string, PlanRow> rows;
  std::istringstream lines(output);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("calibrate/", 0) != 0 && line.rfind("specialists/", 0) != 0 && line.rfind("compare/", 0) != 0)
      continue;
    std::vector<std::string> words;
    std::istringstream split(line);
    for (std::string word; split >> word;) words.push_back(word);
    PlanRow row;
    for (std::size_t w = 1; w + 2 < words.size(); ++w) row.state += (w > 1 ? " " : "") + words[w];
    row.trials = whole_number(words[words.size() - 2]);
    row.left = whole_number(words.back());
    rows[words[0]] = row;
  }
  return rows;
}

TEST(SharedSpecialistRuns, GiveTheSameCalibrationAsRunningTheSpecialists) {
  const std::string adma = std::string(FORAGE_SOURCE_DIR) + "/params/adma.yaml";
  const fs::path unshared = scratch("unshared"), shared = scratch("shared"), store = scratch("store");
  ASSERT_FALSE(experiments::run_calibration(tiny_calibration(unshared, adma, "")).interrupted);
  EXPECT_TRUE(blocks_in(store).empty());
  // Another reading's calibration on the same seeds fills the store: the
  // re-scoring block (uniform, clustered, powerlaw) and the validation block.
  const fs::path gate = scratch("gate.yaml");
  write_file_atomically(gate.string(), "algorithm: adma\nuniform_strategy: " + std::string(FORAGE_SOURCE_DIR) +
                                           "/params/CPFA_u.yaml\nclustered_strategy: " + FORAGE_SOURCE_DIR +
                                           "/params/CPFA_c.yaml\npickup_threshold: 0.9\nnest_threshold: 0.5\n"
                                           "response: gate\npickup_count: 1\nnest_count: 5\n");
  ASSERT_FALSE(experiments::run_calibration(tiny_calibration(scratch("gate"), gate.string(), store)).interrupted);
  const auto blocks = blocks_in(store);
  ASSERT_EQ(blocks.size(), 2u);
  std::vector<std::string> stored;
  for (const auto& block : blocks) stored.push_back(text_of(block));
  EXPECT_NE(stored[0].find("CPFA_m,"), std::string::npos) << stored[0];
  // Today's reading with the stored specialists: every output as when it ran them, and the store unchanged.
  ASSERT_FALSE(experiments::run_calibration(tiny_calibration(shared, adma, store)).interrupted);
  // (history.csv is the GA, which the store does not touch, and holds its clock.)
  for (const char* file : {"candidates.csv", "calibration.csv", "report.md", "ADMA_tiny.yaml"})
    EXPECT_EQ(text_of(shared / file), text_of(unshared / file)) << file;
  ASSERT_EQ(blocks_in(store), blocks);
  for (std::size_t b = 0; b < blocks.size(); ++b) EXPECT_EQ(text_of(blocks[b]), stored[b]);
}

TEST(SharedSpecialistRuns, AreReadFromTheStoreAndAnEditedOneIsRefusedAtItsLine) {
  const std::string adma = std::string(FORAGE_SOURCE_DIR) + "/params/adma.yaml";
  const fs::path store = scratch("store_read");
  ASSERT_FALSE(experiments::run_calibration(tiny_calibration(scratch("first"), adma, store)).interrupted);
  // The re-scoring block is the one holding uniform rows; CPFA_u there delivers 5000 a run now (rows hash redone).
  fs::path rescoring;
  for (const auto& block : blocks_in(store))
    if (text_of(block).find("CPFA_u,uniform,0,") != std::string::npos) rescoring = block;
  ASSERT_FALSE(rescoring.empty());
  std::string body;
  ASSERT_EQ(check_rows_hash(text_of(rescoring), &body), RowsHash::matches);
  std::string edited;
  for (const auto& line : [&] {
         std::vector<std::string> lines;
         for (std::size_t at = 0; at < body.size();) {
           const std::size_t end = body.find('\n', at);
           lines.push_back(body.substr(at, end - at));
           at = end + 1;
         }
         return lines;
       }())
    edited += (line.rfind("CPFA_u,", 0) == 0 ? line.substr(0, line.rfind(',') + 1) + "5000" : line) + "\n";
  write_file_atomically(rescoring.string(), with_rows_hash(edited));
  const fs::path second = scratch("second");
  ASSERT_FALSE(experiments::run_calibration(tiny_calibration(second, adma, store)).interrupted);
  const auto rows = rows_of(second / "calibration.csv");
  std::size_t objective_rows = 0;
  for (std::size_t r = 1; r < rows.size(); ++r)
    if (rows[r][column(rows, "role")] == "objective") {
      ++objective_rows;
      EXPECT_EQ(rows[r][column(rows, "best_specialist")], "CPFA_u");
      EXPECT_DOUBLE_EQ(std::stod(rows[r][column(rows, "specialist_mean")]), 5000.0);
    }
  EXPECT_EQ(objective_rows, 6u);  // start and calibrated, three distributions each
  // Edited without its hash: refused, naming the file and line, before anything is written.
  std::string damaged = text_of(rescoring);
  damaged.replace(damaged.find(",5000\n"), 6, ",4999\n");
  write_file_atomically(rescoring.string(), damaged);
  const fs::path third = scratch("third");
  try {
    experiments::run_calibration(tiny_calibration(third, adma, store));
    ADD_FAILURE() << "an edited block was used";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(rescoring.string() + ":"), std::string::npos) << message;
    EXPECT_NE(message.find("rows hash"), std::string::npos) << message;
  }
  EXPECT_FALSE(fs::exists(third / "report.md"));
}

TEST(AdmaStudy, RunsEveryReadingAndResumesToTheSameTable) {
  const fs::path dir = scratch("adma_study");
  const std::string command = "adma-study --out " + dir.string() +
                              " --readings today,gate --runs 2 --calibration-population 4 --calibration-generations 1 "
                              "--calibration-runs 1 --validation-runs 2 --threads 2" +
                              kTiny;
  // The plan first: every stage to do, the sum of its rows, and nothing written.
  const Result plan = forage(command + " --dry-run");
  ASSERT_EQ(plan.status, 0) << plan.output;
  EXPECT_FALSE(fs::exists(dir)) << "a dry run wrote " << dir;
  const auto planned = plan_rows(plan.output);
  // Per library: 2 readings x 2 objectives of calibration, the shared specialists' runs, the comparison.
  ASSERT_EQ(planned.size(), 2u * (2 * 2 + 2)) << plan.output;
  std::int64_t total = 0;
  for (const auto& [stage, row] : planned) {
    EXPECT_EQ(row.state, "to do") << stage;
    EXPECT_EQ(row.trials, row.left) << stage;
    total += row.left;
  }
  EXPECT_NE(plan.output.find("Trials: " + count_text(total) + " left of " + count_text(total)), std::string::npos)
      << plan.output;
  EXPECT_NE(plan.output.find("Wall time: about "), std::string::npos) << plan.output;
  // 10 algorithms (4 ADMAs, the 5 CPFA sets, DDSA) x 5 distributions x 2 runs.
  EXPECT_EQ(planned.at("compare/published").trials, 10 * 5 * 2);
  // The specialists' re-scoring: 5 sets x (3 + 2 distributions) x 2 runs, once per library.
  EXPECT_EQ(planned.at("specialists/evolved").trials, 5 * 5 * 2);

  ::setenv("FORAGE_PROGRESS_SECONDS", "0", 1);  // a plain progress line at every step
  const Result run = forage(command);
  ::unsetenv("FORAGE_PROGRESS_SECONDS");
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("trials left"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("ADMA study: 100% of " + count_text(total) + " trials done"), std::string::npos)
      << "no progress over the whole study:\n" << run.output.substr(0, 3000);
  // Each library's specialists were re-scored once, in two blocks every calibration read.
  EXPECT_EQ(blocks_in(dir / "specialists" / "published").size(), 2u);
  EXPECT_EQ(blocks_in(dir / "specialists" / "evolved").size(), 2u);
  // The comparison's trials are the plan's.
  EXPECT_EQ(rows_of(dir / "compare" / "published" / "runs.csv").size() - 1,
            static_cast<std::size_t>(planned.at("compare/published").trials));
  const auto rows = rows_of(dir / "table.csv");
  // 2 libraries x 2 objectives x 2 readings x 5 distributions.
  ASSERT_EQ(rows.size(), 1u + 2 * 2 * 2 * 5);
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const double ratio = std::stod(rows[r][column(rows, "ratio")]);
    const double mean = std::stod(rows[r][column(rows, "adma_mean")]);
    const double best = std::stod(rows[r][column(rows, "best_mean")]);
    EXPECT_NEAR(ratio, best > 0 ? mean / best : 1.0, 1e-9);
    EXPECT_EQ(rows[r][column(rows, "best")].rfind("ADMA_", 0), std::string::npos) << "the best is not an ADMA";
    EXPECT_GE(std::stod(rows[r][column(rows, "wilcoxon_p_holm")]), std::stod(rows[r][column(rows, "wilcoxon_p")]));
    // Against the best CPFA set alone too: never a better denominator than the best of all.
    const double cpfa_mean = std::stod(rows[r][column(rows, "best_cpfa_mean")]);
    const double to_cpfa = std::stod(rows[r][column(rows, "ratio_to_best_cpfa")]);
    EXPECT_EQ(rows[r][column(rows, "best_cpfa")].rfind("CPFA_", 0), 0u) << rows[r][column(rows, "best_cpfa")];
    EXPECT_LE(cpfa_mean, best);
    EXPECT_NEAR(to_cpfa, cpfa_mean > 0 ? mean / cpfa_mean : 1.0, 1e-9);
    if (rows[r][column(rows, "best")].rfind("CPFA_", 0) == 0) {
      EXPECT_EQ(rows[r][column(rows, "best_cpfa")], rows[r][column(rows, "best")]);
    }
  }
  // The verdict: a reading is said to hold exactly when its worst ratio is within kAdmaWithinBest of the best,
  // once against the best of all and once against the best CPFA set.
  const std::string report_text = read_whole_file((dir / "report.md").string());
  for (const auto& [label, ratio_column] : {std::pair{"", "ratio"}, std::pair{" against the best CPFA set", "ratio_to_best_cpfa"}})
    for (const char* library : {"published", "evolved"})
      for (const char* objective : {"ratio", "shares"}) {
        const std::string head = fmt::format("- {} library, {} calibration{}: holds under ", library, objective, label);
        const std::size_t at = report_text.find(head);
        ASSERT_NE(at, std::string::npos) << head << "\n" << report_text;
        const std::string line = report_text.substr(at, report_text.find('\n', at) - at);
        const std::string holds = line.substr(head.size(), line.find("; falls short under ") - head.size());
        for (const char* reading : {"today", "gate"}) {
          double worst = 1e300;
          for (std::size_t r = 1; r < rows.size(); ++r)
            if (rows[r][column(rows, "library")] == library && rows[r][column(rows, "objective")] == objective &&
                rows[r][column(rows, "reading")] == reading)
              worst = std::min(worst, std::stod(rows[r][column(rows, ratio_column)]));
          const bool listed = (", " + holds + ",").find(std::string(", ") + reading + ",") != std::string::npos;
          EXPECT_EQ(listed, worst >= 1 - experiments::kAdmaWithinBest) << line << " worst " << worst;
        }
      }
  EXPECT_NE(report_text.find("## Verdict"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "ratio_to_best_published_shares.png"));
  EXPECT_EQ(read_whole_file((dir / "table.csv").string()).rfind("# forage ", 0), 0u) << "no provenance";
  EXPECT_NE(read_whole_file((dir / "report.md").string()).find("# command: forage adma-study"), std::string::npos);
  const std::string table = read_whole_file((dir / "table.csv").string());
  // Finished: again, nothing changes; other settings are refused.
  const Result again = forage(command);
  EXPECT_EQ(again.status, 0) << again.output;
  EXPECT_EQ(read_whole_file((dir / "table.csv").string()), table);
  const Result other = forage("adma-study --out " + dir.string() + " --readings today --runs 2" + kTiny);
  EXPECT_EQ(other.status, 2) << other.output;
  // Finished: the plan says every stage is done and nothing is left; for other settings it refuses.
  const Result done = forage(command + " --dry-run");
  ASSERT_EQ(done.status, 0) << done.output;
  for (const auto& [stage, row] : plan_rows(done.output)) {
    EXPECT_EQ(row.state, "done") << stage;
    EXPECT_EQ(row.left, 0) << stage;
  }
  EXPECT_NE(done.output.find("Trials: 0 left of " + count_text(total)), std::string::npos) << done.output;
  EXPECT_NE(done.output.find("measured by this study's calibrations"), std::string::npos) << done.output;
  const Result other_plan = forage("adma-study --out " + dir.string() + " --readings today --runs 2 --dry-run" + kTiny);
  EXPECT_EQ(other_plan.status, 2) << other_plan.output;
  EXPECT_NE(other_plan.output.find("other settings"), std::string::npos) << other_plan.output;
  // A calibration whose GA is saved but not its re-scoring: the plan has only the re-scoring left (its
  // candidates: the start, 1 generation's best, 3 finalists, on 3 distributions x 2 runs, and the validation's
  // 2 x 2 x 2; the specialists are stored), and the study continues to the same table.
  fs::remove(dir / "calibrate" / "evolved" / "gate" / "shares" / "report.md");
  const auto resumed_plan = plan_rows(forage(command + " --dry-run").output);
  EXPECT_EQ(resumed_plan.at("calibrate/evolved/gate/shares").state, "generation 1/1 saved");
  EXPECT_EQ(resumed_plan.at("calibrate/evolved/gate/shares").left, (1 + 1 + 3) * 3 * 2 + 2 * 2 * 2);
  EXPECT_EQ(resumed_plan.at("specialists/evolved").left, 0);
  ASSERT_EQ(forage(command).status, 0);
  EXPECT_EQ(read_whole_file((dir / "table.csv").string()), table);
}

TEST(AdmaStudy, DryRunTakesAPaceAndRefusesBadOnes) {
  const fs::path dir = scratch("adma_study_pace");
  const std::string command = "adma-study --out " + dir.string() + " --readings today --libraries published --dry-run";
  const Result paced = forage(command + " --pace 0.5");
  ASSERT_EQ(paced.status, 0) << paced.output;
  // The default study of one reading, one library: its trials at half a second each.
  const auto planned = plan_rows(paced.output);
  std::int64_t left = 0;
  for (const auto& [stage, row] : planned) left += row.left;
  EXPECT_NE(paced.output.find("Wall time: about " + duration_text(0.5 * static_cast<double>(left)) + " (0.5 s a trial: --pace)"),
            std::string::npos)
      << paced.output;
  EXPECT_FALSE(fs::exists(dir));
  for (const char* bad : {" --pace -1", " --pace zero"}) {
    const Result refused = forage(command + bad);
    EXPECT_EQ(refused.status, 2) << bad << refused.output;
    EXPECT_NE(refused.output.find("--pace"), std::string::npos) << refused.output;
  }
  const Result without = forage("adma-study --out " + dir.string() + " --pace 1");
  EXPECT_EQ(without.status, 2) << without.output;
  EXPECT_NE(without.output.find("--dry-run"), std::string::npos) << without.output;
  EXPECT_FALSE(fs::exists(dir));
}

}  // namespace
}  // namespace forage
