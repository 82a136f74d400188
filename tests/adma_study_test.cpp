// forage calibrate --objective shares and forage adma-study on a tiny
// scenario, through the command line: the shares objective is the logit
// misfit of the shares the calibration reports, the chosen candidate has the
// best of it, a reading's extra genes are fitted, and the study writes its
// table from its comparisons' runs, resumes to the same table, and refuses
// other settings.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "experiments/adma_calibration.hpp"
#include "experiments/adma_study.hpp"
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

TEST(AdmaStudy, RunsEveryReadingAndResumesToTheSameTable) {
  const fs::path dir = scratch("adma_study");
  const std::string command = "adma-study --out " + dir.string() +
                              " --readings today,gate --runs 2 --calibration-population 4 --calibration-generations 1 "
                              "--calibration-runs 1 --validation-runs 2 --threads 2" +
                              kTiny;
  const Result run = forage(command);
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("trials left"), std::string::npos) << run.output;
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
  }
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
}

}  // namespace
}  // namespace forage
