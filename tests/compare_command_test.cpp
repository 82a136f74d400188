// `forage compare` end to end, run as a subprocess on a reduced scenario:
// every file with the expected rows and keys, input errors refused before
// anything is written, and the same runs.csv at 1 and 2 threads.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/csv_rows.hpp"

namespace fs = std::filesystem;

namespace {

using forage::test_support::csv_rows;

const std::vector<std::string> kDistributions = {"uniform", "clustered", "powerlaw", "jumble", "mystery"};
const std::vector<std::string> kAlgorithms = {"ADMA", "CPFA_u", "CPFA_c", "CPFA_p", "CPFA_j", "CPFA_m", "DDSA"};
const std::string kReduced = "--set duration=300 --set robots=6 --set resources=100 --set arena_size=8";

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}


struct Outcome {
  int status = -1;
  std::string out, err;
};

class CompareCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() /
            (std::string("forage_compare_") + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(root_);
  }

  // Runs forage with `arguments`; the plots' fontconfig leaks are not ours
  // (see tests/analysis_plots_test.cpp), so leak checking is off for it.
  Outcome forage(const std::string& arguments) {
    const auto out = root_ / "stdout.txt", err = root_ / "stderr.txt";
    const std::string command = "ASAN_OPTIONS=detect_leaks=0 LSAN_OPTIONS=detect_leaks=0 " +
                                std::string(FORAGE_BINARY) + " " + arguments + " > " + out.string() + " 2> " +
                                err.string();
    const int raw = std::system(command.c_str());
    Outcome outcome;
    outcome.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    outcome.out = read(out);
    outcome.err = read(err);
    return outcome;
  }

  fs::path root_;
};

TEST_F(CompareCommand, ThreeRunsWriteEveryFileWithTheExpectedRowsAndKeys) {
  const auto dir = root_ / "out";
  const auto outcome = forage("compare --out " + dir.string() + " --runs 3 --threads 2 " + kReduced);
  ASSERT_EQ(outcome.status, 0) << outcome.err;

  for (const auto& d : kDistributions) {
    for (const auto* extension : {".png", ".svg"}) {
      const auto picture = dir / ("boxplot_" + d + extension);
      ASSERT_TRUE(fs::exists(picture)) << picture;
      EXPECT_GT(fs::file_size(picture), 1000u) << picture;
    }
    EXPECT_EQ(read(dir / ("boxplot_" + d + ".png")).substr(1, 3), "PNG");
    EXPECT_NE(outcome.out.find(d + ": resources delivered"), std::string::npos) << "no printed table for " << d;
  }
  EXPECT_EQ(read(dir / "strategy_share.png").substr(1, 3), "PNG");
  EXPECT_TRUE(fs::exists(dir / "strategy_share.svg"));
  EXPECT_TRUE(fs::exists(dir / "scenario.yaml"));

  // runs.csv: one row per (distribution, algorithm, run), every algorithm on the same seed per run.
  const auto rows = csv_rows(read(dir / "runs.csv"));
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0], (std::vector<std::string>{"distribution", "strategy", "trial", "seed", "delivered",
                                               "deliveries_per_minute", "collisions", "pheromones_laid",
                                               "site_fidelity_returns", "distance_driven", "uniform_strategy_choices",
                                               "clustered_strategy_choices", "initially_isolated_resources",
                                               "initial_resources", "placed_distribution"}));
  ASSERT_EQ(rows.size(), 1 + kDistributions.size() * kAlgorithms.size() * 3);
  std::set<std::tuple<std::string, std::string, std::string>> seen;
  std::map<std::pair<std::string, std::string>, std::string> seed_of_run, isolated_of_run;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& r = rows[i];
    ASSERT_EQ(r.size(), 15u) << "row " << i;
    EXPECT_TRUE(seen.insert({r[0], r[1], r[2]}).second) << "duplicate row " << i;
    EXPECT_NE(std::find(kDistributions.begin(), kDistributions.end(), r[0]), kDistributions.end());
    EXPECT_NE(std::find(kAlgorithms.begin(), kAlgorithms.end(), r[1]), kAlgorithms.end());
    const auto [seed, fresh] = seed_of_run.emplace(std::make_pair(r[0], r[2]), r[3]);
    EXPECT_EQ(seed->second, r[3]) << "run " << r[2] << " of " << r[0] << ": " << r[1] << " got another seed";
    const auto [isolated, first] =
        isolated_of_run.emplace(std::make_pair(r[0], r[2]), r[12] + "/" + r[13] + "/" + r[14]);
    EXPECT_EQ(isolated->second, r[12] + "/" + r[13] + "/" + r[14]) << "different placements for " << r[1];
    EXPECT_EQ(r[13], "100");
    if (r[1] != "ADMA") {
      EXPECT_EQ(r[10] + r[11], "00") << "only ADMA records decisions";
    }
  }
  EXPECT_EQ(seen.size(), kDistributions.size() * kAlgorithms.size() * 3);

  // summary.json: per distribution and algorithm the statistics, p against ADMA, the best.
  const auto summary = nlohmann::json::parse(read(dir / "summary.json"));
  EXPECT_EQ(summary.at("seed"), 1);
  EXPECT_EQ(summary.at("runs"), 3);
  EXPECT_EQ(summary.at("reference"), "ADMA");
  EXPECT_EQ(summary.at("scenario").at("robots"), 6);
  EXPECT_EQ(summary.at("scenario").at("duration"), 300);
  ASSERT_EQ(summary.at("distributions").size(), kDistributions.size());
  for (std::size_t d = 0; d < kDistributions.size(); ++d) {
    const auto& distribution = summary["distributions"][d];
    EXPECT_EQ(distribution.at("distribution"), kDistributions[d]);
    const auto best = distribution.at("best").get<std::string>();
    EXPECT_NE(std::find(kAlgorithms.begin(), kAlgorithms.end(), best), kAlgorithms.end());
    ASSERT_EQ(distribution.at("algorithms").size(), kAlgorithms.size());
    double best_mean = -1;
    for (std::size_t a = 0; a < kAlgorithms.size(); ++a) {
      const auto& entry = distribution["algorithms"][a];
      EXPECT_EQ(entry.at("algorithm"), kAlgorithms[a]);
      EXPECT_EQ(entry.at("n"), 3);
      for (const auto* key : {"mean", "sd", "ci95_low", "ci95_high", "median", "q1", "q3", "min", "max"})
        EXPECT_TRUE(entry.contains(key)) << key;
      EXPECT_LE(entry.at("ci95_low").get<double>(), entry.at("mean").get<double>());
      EXPECT_GE(entry.at("ci95_high").get<double>(), entry.at("mean").get<double>());
      if (a == 0) {
        EXPECT_EQ(entry.at("p_value_text"), "\u2014");
        EXPECT_TRUE(entry.at("p_value").is_null());
      } else {
        const auto text = entry.at("p_value_text").get<std::string>();
        EXPECT_TRUE(text == "<0.0001" || (text.size() == 6 && text[1] == '.')) << text;
      }
      best_mean = std::max(best_mean, entry.at("mean").get<double>());
    }
    const auto best_entry = std::find_if(distribution["algorithms"].begin(), distribution["algorithms"].end(),
                                         [&](const nlohmann::json& e) { return e.at("algorithm") == best; });
    EXPECT_EQ(best_entry->at("mean").get<double>(), best_mean);
  }
  ASSERT_TRUE(summary.at("strategy_share").is_array());
  ASSERT_EQ(summary["strategy_share"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& row = summary["strategy_share"][i];
    EXPECT_EQ(row.at("distribution"), kDistributions[i]);
    EXPECT_GT(row.at("decisions").get<int>(), 0);
    EXPECT_EQ(row.at("initial_resources"), 300);
    // The per-run columns' names (issue 33, cut 8: cpfa_u_choices, cpfa_u_share, initially_isolated).
    for (const auto* key : {"uniform_strategy_choices", "uniform_strategy_share", "uniform_strategy_share_ci95",
                            "initially_isolated_resources", "isolated_share", "isolated_share_ci95"})
      EXPECT_TRUE(row.contains(key)) << key;
    for (const auto& [key, value] : row.items()) EXPECT_NE(key.rfind("cpfa_u", 0), 0u) << key;
  }
  // Clustered resources are never isolated at the start (0.15 m grid, 0.283 m survey radius).
  EXPECT_EQ(summary["strategy_share"][1].at("initially_isolated_resources"), 0);

  // report.md: the tables, every picture by relative link, the scenario and seed.
  const auto report = read(dir / "report.md");
  for (const auto& d : kDistributions) {
    EXPECT_NE(report.find("## " + d), std::string::npos) << d;
    EXPECT_NE(report.find("](boxplot_" + d + ".png)"), std::string::npos) << d;
  }
  EXPECT_NE(report.find("](strategy_share.png)"), std::string::npos);
  EXPECT_NE(report.find("| ADMA | 3 |"), std::string::npos);
  EXPECT_NE(report.find("- Seed: 1"), std::string::npos);
  EXPECT_NE(report.find("`duration=300`"), std::string::npos);
  EXPECT_NE(report.find("arena_size: 8"), std::string::npos);
  EXPECT_NE(outcome.out.find("best: "), std::string::npos);
}

TEST_F(CompareCommand, UnknownNamesExitTwoAndCreateNothing) {
  const auto dir = root_ / "never";
  auto outcome = forage("compare --out " + dir.string() + " --runs 3 --algorithms ADMA,CPFA_x " + kReduced);
  EXPECT_EQ(outcome.status, 2);
  EXPECT_NE(outcome.err.find("did you mean"), std::string::npos) << outcome.err;
  EXPECT_NE(outcome.err.find("CPFA_x"), std::string::npos) << outcome.err;
  EXPECT_FALSE(fs::exists(dir));

  outcome = forage("compare --out " + dir.string() + " --runs 3 --distributions uniform,clusterd " + kReduced);
  EXPECT_EQ(outcome.status, 2);
  EXPECT_NE(outcome.err.find("clustered"), std::string::npos) << "expected a suggestion: " << outcome.err;
  EXPECT_FALSE(fs::exists(dir));

  outcome = forage("compare --out " + dir.string() + " --runs 3 --algorithms ADMA,ADMA " + kReduced);
  EXPECT_EQ(outcome.status, 2);
  EXPECT_FALSE(fs::exists(dir));

  outcome = forage("compare --out " + dir.string() + " --runs 3 --set robts=6");
  EXPECT_EQ(outcome.status, 2);
  EXPECT_FALSE(fs::exists(dir));
}

TEST_F(CompareCommand, ExistingNonEmptyDirectoryIsRefusedUnlessForced) {
  const auto dir = root_ / "taken";
  fs::create_directories(dir);
  { std::ofstream(dir / "notes.txt") << "mine\n"; }
  const std::string arguments = "compare --out " + dir.string() + " --runs 2 --distributions uniform " +
                                "--algorithms CPFA_u,DDSA " + kReduced;
  auto outcome = forage(arguments);
  EXPECT_EQ(outcome.status, 2);
  EXPECT_NE(outcome.err.find("--force"), std::string::npos) << outcome.err;
  EXPECT_FALSE(fs::exists(dir / "runs.csv"));

  outcome = forage(arguments + " --force");
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  EXPECT_TRUE(fs::exists(dir / "runs.csv"));
  EXPECT_EQ(read(dir / "notes.txt"), "mine\n");  // other files are left alone

  // An empty existing directory is fine without --force.
  fs::create_directories(root_ / "empty");
  outcome = forage("compare --out " + (root_ / "empty").string() + " --runs 2 --distributions uniform " +
                   "--algorithms CPFA_u " + kReduced);
  EXPECT_EQ(outcome.status, 0) << outcome.err;
}

TEST_F(CompareCommand, WithoutAdmaTheStrategySharePictureIsOmittedAndSaidSo) {
  const auto dir = root_ / "no_adma";
  const auto outcome = forage("compare --out " + dir.string() +
                              " --runs 2 --distributions uniform,mystery --algorithms CPFA_u,DDSA " + kReduced);
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  EXPECT_FALSE(fs::exists(dir / "strategy_share.png"));
  EXPECT_FALSE(fs::exists(dir / "boxplot_clustered.png"));
  EXPECT_TRUE(fs::exists(dir / "boxplot_mystery.png"));
  const auto summary = nlohmann::json::parse(read(dir / "summary.json"));
  EXPECT_TRUE(summary.at("strategy_share").is_null());
  EXPECT_EQ(summary.at("reference"), "CPFA_u");  // the first algorithm when ADMA is absent
  EXPECT_NE(read(dir / "report.md").find("Not drawn: no ADMA strategy is among"), std::string::npos);
  EXPECT_NE(outcome.out.find("not drawn"), std::string::npos);
  EXPECT_EQ(csv_rows(read(dir / "runs.csv")).size(), 1u + 2 * 2 * 2);
}

TEST_F(CompareCommand, SameSeedGivesIdenticalRunsAtOneAndTwoThreads) {
  const std::string common = " --runs 3 --seed 42 " + kReduced;
  const auto one = forage("compare --out " + (root_ / "one").string() + " --threads 1" + common);
  ASSERT_EQ(one.status, 0) << one.err;
  const auto two = forage("compare --out " + (root_ / "two").string() + " --threads 2" + common);
  ASSERT_EQ(two.status, 0) << two.err;
  // The rows (the '#' provenance lines name each command's --out).
  const auto csv = csv_rows(read(root_ / "one" / "runs.csv"));
  EXPECT_EQ(csv.size(), 1 + kDistributions.size() * kAlgorithms.size() * 3);
  EXPECT_EQ(csv, csv_rows(read(root_ / "two" / "runs.csv")));
  EXPECT_EQ(csv_rows(read(root_ / "one" / "deliveries_by_minute.csv")),
            csv_rows(read(root_ / "two" / "deliveries_by_minute.csv")));
  // Another seed gives other runs (the test can tell seeds apart).
  const auto other = forage("compare --out " + (root_ / "other").string() + " --threads 2 --runs 3 --seed 43 " + kReduced);
  ASSERT_EQ(other.status, 0) << other.err;
  EXPECT_NE(csv, csv_rows(read(root_ / "other" / "runs.csv")));
}

}  // namespace
