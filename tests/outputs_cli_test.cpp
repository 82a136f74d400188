// Through the forage binary: strategies given as names, files and
// directories everywhere (export, then compare them mixed), re-scored
// evolution results, the one output schema with provenance, and the paper
// cuts (--csv -, outputs through links and pipes, render's seed and SVG,
// robots=N, progress without a terminal). No test here depends on how many
// resources a strategy delivers: the simulator model may change.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "evaluators/output_schema.hpp"
#include "sim/strategy.hpp"

namespace forage {
namespace {

namespace fs = std::filesystem;

const std::string kSmall = " --set duration=120 --set robots=6 --set resources=100 --set arena_size=8";
const std::string kParams = std::string(FORAGE_SOURCE_DIR) + "/params";

struct Outcome {
  int status = -1;
  std::string out, err;
};

class OutputsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() / (std::string("forage_outputs_") + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(root_);
  }

  // Runs forage in root_ (so relative output paths land there).
  Outcome forage(const std::string& arguments, const std::string& environment = "") {
    const auto out = root_ / "stdout.txt", err = root_ / "stderr.txt";
    const std::string command = "cd " + root_.string() + " && ASAN_OPTIONS=detect_leaks=0 LSAN_OPTIONS=detect_leaks=0 " +
                                environment + " " + std::string(FORAGE_BINARY) + " " + arguments + " > " +
                                out.string() + " 2> " + err.string();
    const int raw = std::system(command.c_str());
    Outcome outcome;
    outcome.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    outcome.out = read_whole_file(out.string());
    outcome.err = read_whole_file(err.string());
    return outcome;
  }

  // A copy of a shipped strategy file under another name.
  fs::path renamed_copy(const std::string& stem, const std::string& name, const fs::path& directory) {
    fs::create_directories(directory);
    std::string text = read_whole_file(kParams + "/" + stem + ".yaml");
    text = std::regex_replace(text, std::regex("name: [A-Za-z_]+"), "name: " + name);
    const auto path = directory / (name + ".yaml");
    std::ofstream(path) << text;
    return path;
  }

  fs::path root_;
};

// Lines of a CSV without its '#' provenance lines.
std::vector<std::string> data_lines(const std::string& csv) {
  std::vector<std::string> lines;
  std::istringstream stream(csv);
  std::string line;
  while (std::getline(stream, line))
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  return lines;
}

std::string header_of(const std::string& csv) { return data_lines(csv).at(0) + "\n"; }

TEST_F(OutputsCli, ExportThenCompareWithFilesDirectoriesAndNamesMixed) {
  // (elites=1: the default 4 elites leave no room for children in a population of 4.)
  auto outcome = forage("evolve -d clustered --out run --set population=4 --set elites=1 --set generations=2 "
                        "--set trials=2 --set rescore_trials=3 --set rescore_finalists=2 --threads 2" + kSmall);
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  // The re-scored choice is reported beside the score it had during evolution.
  EXPECT_NE(outcome.out.find("Chosen on fresh seeds"), std::string::npos) << outcome.out;
  EXPECT_NE(outcome.out.find("during evolution"), std::string::npos) << outcome.out;
  const auto best = sim::load_strategy((root_ / "run/best.yaml").string());
  ASSERT_TRUE(best.provenance);
  EXPECT_FALSE(best.provenance->rescored_mean.empty());
  EXPECT_EQ(best.provenance->rescored_trials, "3");
  const auto history = data_lines(read_whole_file((root_ / "run/history.csv").string()));
  EXPECT_NE(history.at(0).find("rescored_mean,rescored_ci95_low,rescored_ci95_high"), std::string::npos);
  EXPECT_EQ(history.at(1).substr(0, 2), "1,") << "generations are numbered from 1";
  const auto rescored = data_lines(read_whole_file((root_ / "run/rescored.csv").string()));
  EXPECT_GE(rescored.size(), 3u) << "a generation's best and a finalist at least";
  // Plain CSV: every row has the header's fields (a source has no comma).
  const auto fields = [](const std::string& line) { return std::count(line.begin(), line.end(), ',') + 1; };
  for (const auto& line : rescored) EXPECT_EQ(fields(line), fields(rescored.at(0))) << line;

  // Export into a library directory, with an ADMA file running it.
  fs::create_directories(root_ / "library");
  outcome = forage("export run --name CPFA_mine --to library/CPFA_mine.yaml --adma library/adma_mine.yaml --threads 2");
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const auto adma = sim::load_strategy((root_ / "library/adma_mine.yaml").string());
  ASSERT_TRUE(std::holds_alternative<sim::AdmaSettings>(adma.strategy));
  EXPECT_EQ(adma.name, "ADMA_CPFA_mine");
  // Issue 33, cut 9: the ADMA file export writes says which forage and which command made it.
  const std::string adma_text = read_whole_file((root_ / "library/adma_mine.yaml").string());
  EXPECT_EQ(adma_text.rfind("# forage ", 0), 0u) << adma_text;
  EXPECT_NE(adma_text.find("# command: "), std::string::npos) << adma_text;
  EXPECT_NE(adma_text.find("--adma library/adma_mine.yaml"), std::string::npos) << adma_text;
  // Evolved on clustered: the exported set is ADMA's clustered strategy.
  EXPECT_EQ(fs::path(std::get<sim::AdmaSettings>(adma.strategy).clustered_strategy_file).filename(), "CPFA_mine.yaml");
  // Issue 33, cut 6: a partner beside the ADMA file is named by its bare name,
  // however either path was reached (here the output through a symbolic link).
  fs::create_directories(root_ / "beside");
  fs::copy_file(std::string(FORAGE_SOURCE_DIR) + "/params/CPFA_u.yaml", root_ / "beside/CPFA_u.yaml");
  fs::create_directory_symlink(root_ / "beside", root_ / "linked");
  outcome = forage("export run --name CPFA_link --to linked/CPFA_link.yaml --adma linked/adma_link.yaml "
                   "--adma-with beside/CPFA_u.yaml --threads 2");
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const std::string linked = read_whole_file((root_ / "beside/adma_link.yaml").string());
  EXPECT_NE(linked.find("uniform_strategy: \"CPFA_u.yaml\""), std::string::npos) << linked;
  EXPECT_NE(linked.find("clustered_strategy: \"CPFA_link.yaml\""), std::string::npos) << linked;

  // The exported set is the re-scored choice.
  const auto exported = sim::load_strategy((root_ / "library/CPFA_mine.yaml").string());
  EXPECT_EQ(sim::to_vector(std::get<sim::CpfaParameters>(exported.strategy)),
            sim::to_vector(std::get<sim::CpfaParameters>(best.strategy)));

  // compare: a directory (both files), a shipped name and a file, mixed.
  const auto extra = renamed_copy("CPFA_p", "CPFA_p_copy", root_ / "elsewhere");
  outcome = forage("compare --out cmp --runs 2 --distributions clustered --algorithms library,cpfa_u," +
                   extra.string() + kSmall);
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const auto summary = nlohmann::json::parse(read_whole_file((root_ / "cmp/summary.json").string()));
  std::vector<std::string> labels;
  for (const auto& entry : summary["distributions"][0]["algorithms"]) labels.push_back(entry["algorithm"]);
  // A directory's files in file-name order (CPFA_mine.yaml before adma_mine.yaml), then the others as listed.
  EXPECT_EQ(labels, (std::vector<std::string>{"CPFA_mine", "ADMA_CPFA_mine", "CPFA_u", "CPFA_p_copy"}));
  EXPECT_EQ(summary["reference"], "ADMA_CPFA_mine");  // the first ADMA strategy when none is labelled ADMA
  // Every strategy's files are recorded with their content hashes.
  const auto& strategies = summary["provenance"]["strategies"];
  ASSERT_EQ(strategies.size(), 4u);
  EXPECT_EQ(strategies[1]["files"].size(), 3u);  // the ADMA file and its two CPFA files
  EXPECT_EQ(strategies[0]["files"][0]["hash"],
            content_hash(read_whole_file((root_ / "library/CPFA_mine.yaml").string())));
}

TEST_F(OutputsCli, NamesAreMatchedOneWayAndDuplicatesRefused) {
  // Any case finds a library name, in evaluate as in compare.
  auto outcome = forage("evaluate cpfa_U -d uniform --trials 1" + kSmall);
  EXPECT_EQ(outcome.status, 0) << outcome.err;
  outcome = forage("evaluate CPFA_q -d uniform --trials 1" + kSmall);
  EXPECT_EQ(outcome.status, 2);
  EXPECT_NE(outcome.err.find("did you mean"), std::string::npos) << outcome.err;
  // Two strategies labelled CPFA_u: refused, naming both files.
  const auto copy = renamed_copy("CPFA_c", "CPFA_u", root_ / "copies");
  outcome = forage("compare --out never --runs 2 --distributions uniform --algorithms CPFA_u," + copy.string() + kSmall);
  EXPECT_EQ(outcome.status, 2);
  EXPECT_NE(outcome.err.find("two strategies are named CPFA_u"), std::string::npos) << outcome.err;
  EXPECT_NE(outcome.err.find(copy.string()), std::string::npos) << outcome.err;
  EXPECT_FALSE(fs::exists(root_ / "never"));
  // The same label through a sub-library is that label with the sub-library's name in front.
  fs::copy(kParams, root_ / "lib", fs::copy_options::recursive);
  renamed_copy("CPFA_c", "CPFA_u", root_ / "lib/evolved");
  outcome = forage("compare --out beside --runs 2 --distributions uniform --algorithms evolved/CPFA_u,CPFA_u" + kSmall,
                   "FORAGE_PARAMS=" + (root_ / "lib").string());
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const auto summary = nlohmann::json::parse(read_whole_file((root_ / "beside/summary.json").string()));
  std::vector<std::string> labels;
  for (const auto& entry : summary["distributions"][0]["algorithms"]) labels.push_back(entry["algorithm"]);
  EXPECT_EQ(labels, (std::vector<std::string>{"evolved/CPFA_u", "CPFA_u"}));
  // A directory where one strategy is wanted is refused (render draws one).
  renamed_copy("CPFA_p", "CPFA_p2", root_ / "copies");
  outcome = forage("render copies -d uniform --at 10 --out x.png" + kSmall);
  EXPECT_EQ(outcome.status, 2);
  EXPECT_NE(outcome.err.find("takes one"), std::string::npos) << outcome.err;
  // evaluate takes the directory: every strategy in it, on the same seeds.
  outcome = forage("evaluate copies -d uniform --trials 2 --csv all.csv" + kSmall);
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const auto rows = data_lines(read_whole_file((root_ / "all.csv").string()));
  EXPECT_EQ(rows.size(), 1u + 2 * 2);
}

TEST_F(OutputsCli, EvaluateAndCompareShareOneSchemaWithProvenance) {
  auto outcome = forage("evaluate CPFA_u -d uniform --trials 2 --seed 5 --csv trials.csv --set robots=6 "
                        "--set duration=120 --set resources=100 --set arena_size=8");
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const auto csv = read_whole_file((root_ / "trials.csv").string());
  EXPECT_EQ(header_of(csv), evaluators::run_csv_header());
  EXPECT_NE(csv.find("# forage "), std::string::npos);
  EXPECT_NE(csv.find(" commit "), std::string::npos);
  EXPECT_NE(csv.find("--set robots=6"), std::string::npos) << "the overrides are recorded";
  EXPECT_NE(csv.find(" start_columns=6 "), std::string::npos) << "the full scenario is recorded";
  EXPECT_NE(csv.find("derive_seed(5, t)"), std::string::npos);
  EXPECT_NE(csv.find("xxh64:"), std::string::npos);

  outcome = forage("compare --out cmp --runs 2 --distributions uniform --algorithms CPFA_u,DDSA" + kSmall);
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const auto runs = read_whole_file((root_ / "cmp/runs.csv").string());
  EXPECT_EQ(header_of(runs), evaluators::run_csv_header());
  EXPECT_NE(runs.find("# forage "), std::string::npos);
  // The same trial is the same row in both: compare's uniform base seed
  // reproduces with evaluate --seed (see comparison/comparison.hpp).
  const auto summary = nlohmann::json::parse(read_whole_file((root_ / "cmp/summary.json").string()));
  const auto base = summary["distributions"][0]["distribution_seed"].get<std::uint64_t>();
  outcome = forage("evaluate CPFA_u -d uniform --trials 2 --csv - --seed " + std::to_string(base) + kSmall);
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const auto evaluated = data_lines(outcome.out);
  const auto compared = data_lines(runs);
  ASSERT_EQ(evaluated.size(), 3u);
  EXPECT_EQ(evaluated[1], compared[1]);
  EXPECT_EQ(evaluated[2], compared[2]);
  // With the CSV on stdout the summary goes to stderr.
  EXPECT_NE(outcome.err.find("resources delivered"), std::string::npos);
  EXPECT_EQ(summary["provenance"]["forage_version"], "0.1.0");
  EXPECT_FALSE(summary["provenance"]["forage_commit"].get<std::string>().empty());

  // Deliveries over time: one row per run and minute (120 s: 2 minutes), and a picture.
  const auto minutes = data_lines(read_whole_file((root_ / "cmp/deliveries_by_minute.csv").string()));
  EXPECT_EQ(minutes.size(), 1u + 2 * 2 * 2);
  EXPECT_EQ(minutes[0], "distribution,strategy,trial,minute,delivered");
  EXPECT_EQ(read_whole_file((root_ / "cmp/deliveries_uniform.png").string()).substr(1, 3), "PNG");
  const auto report = read_whole_file((root_ / "cmp/report.md").string());
  EXPECT_NE(report.find("](deliveries_uniform.png)"), std::string::npos);
  EXPECT_NE(report.find("## Summary"), std::string::npos);
  EXPECT_NE(report.find("Wilcoxon p (Holm)"), std::string::npos);
  EXPECT_NE(report.find("bootstrap percentile"), std::string::npos);
}

TEST_F(OutputsCli, EvaluateJsonHasRunsAndDeliveriesPerMinute) {
  const auto outcome = forage("evaluate CPFA_u -d uniform --trials 2 --json" + kSmall);
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const auto json = nlohmann::json::parse(outcome.out);
  ASSERT_EQ(json["evaluations"].size(), 1u);
  const auto& evaluation = json["evaluations"][0];
  ASSERT_EQ(evaluation["runs"].size(), 2u);
  const auto& series = evaluation["runs"][0]["delivered_by_minute"];
  ASSERT_EQ(series.size(), 2u);
  EXPECT_LE(series[0].get<int>(), series[1].get<int>());
  EXPECT_EQ(series[1], evaluation["runs"][0]["delivered"]);
  EXPECT_EQ(json["provenance"]["overrides"]["robots"], "6");
  EXPECT_EQ(json["provenance"]["scenario"]["robots"], 6);
  EXPECT_GE(evaluation["ci95_low"].get<double>(), evaluation["min"].get<double>());
}

TEST_F(OutputsCli, OutputsAreWrittenIntoLinksAndPipesNeverReplacingThem) {
  // A symbolic link to a regular file: the file is replaced, the link stays.
  std::ofstream(root_ / "target.csv") << "old\n";
  fs::create_symlink(root_ / "target.csv", root_ / "link.csv");
  auto outcome = forage("evaluate CPFA_u -d uniform --trials 1 --csv link.csv" + kSmall);
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  EXPECT_TRUE(fs::is_symlink(root_ / "link.csv"));
  EXPECT_EQ(header_of(read_whole_file((root_ / "target.csv").string())), evaluators::run_csv_header());
  // A named pipe is written into, not renamed over.
  ASSERT_EQ(::mkfifo((root_ / "pipe").c_str(), 0600), 0);
  // (`cd root && forage ... &` runs in a background subshell, so cat gets full paths.)
  outcome = forage("evaluate CPFA_u -d uniform --trials 1 --csv pipe" + kSmall + " & cat " + (root_ / "pipe").string() +
                   " > " + (root_ / "from_pipe.csv").string() + "; wait");
  EXPECT_TRUE(fs::is_fifo(root_ / "pipe"));
  EXPECT_EQ(header_of(read_whole_file((root_ / "from_pipe.csv").string())), evaluators::run_csv_header());
  // /dev/stdout stays a device and the rows arrive on standard output.
  outcome = forage("evaluate CPFA_u -d uniform --trials 1 --csv /dev/stdout" + kSmall);
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  EXPECT_EQ(header_of(outcome.out), evaluators::run_csv_header());
  EXPECT_FALSE(fs::is_regular_file("/dev/stdout"));
  // --csv - and --json both want standard output.
  outcome = forage("evaluate CPFA_u -d uniform --trials 1 --csv - --json" + kSmall);
  EXPECT_EQ(outcome.status, 2);
}

TEST_F(OutputsCli, RenderDrawsEvaluatesTrialAndWritesSvg) {
  // At the end of the run, render's count is evaluate's trial 0 (and trial 1 with --trial 1).
  auto outcome = forage("evaluate CPFA_u -d uniform --trials 2 --seed 3 --json" + kSmall);
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const auto runs = nlohmann::json::parse(outcome.out)["evaluations"][0]["runs"];
  for (int trial = 0; trial < 2; ++trial) {
    outcome = forage("render CPFA_u -d uniform --at 120 --seed 3 --trial " + std::to_string(trial) +
                     " --out arena.svg" + kSmall);
    ASSERT_EQ(outcome.status, 0) << outcome.err;
    EXPECT_NE(outcome.out.find(", " + std::to_string(runs[trial]["delivered"].get<int>()) + " delivered)"),
              std::string::npos)
        << outcome.out;
  }
  // DDSA runs on its own clock (32 ticks a second); --at is simulated seconds all the same.
  outcome = forage("evaluate ddsa -d uniform --trials 1 --seed 3 --json" + kSmall);
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const int ddsa_delivered = nlohmann::json::parse(outcome.out)["evaluations"][0]["runs"][0]["delivered"].get<int>();
  outcome = forage("render ddsa -d uniform --at 120 --seed 3 --out ddsa.svg" + kSmall);
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  EXPECT_NE(outcome.out.find("(t = 120 s, " + std::to_string(ddsa_delivered) + " delivered)"), std::string::npos)
      << outcome.out;
  const auto svg = read_whole_file((root_ / "arena.svg").string());
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u) << svg.substr(0, 40);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  outcome = forage("render CPFA_u -d uniform --at 10 --out arena.png" + kSmall);
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  EXPECT_EQ(read_whole_file((root_ / "arena.png").string()).substr(1, 3), "PNG");
}

TEST_F(OutputsCli, RobotsGrowTheStartGridUnlessTheGridIsGiven) {
  auto outcome = forage("evaluate CPFA_u -d uniform --trials 1 --set robots=48 --set duration=30");
  EXPECT_EQ(outcome.status, 0) << outcome.err;
  outcome = forage("evaluate CPFA_u -d uniform --trials 1 --set robots=48 --set start_columns=6 --set duration=30");
  EXPECT_EQ(outcome.status, 2);
  EXPECT_NE(outcome.err.find("start_rows"), std::string::npos) << outcome.err;
}

TEST_F(OutputsCli, ProgressWithoutATerminalIsPlainLines) {
  // stderr is a file here: plain lines (every 0 s), no carriage returns.
  auto outcome = forage("evaluate CPFA_u -d uniform --trials 3" + kSmall, "FORAGE_PROGRESS_SECONDS=0");
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  EXPECT_NE(outcome.err.find("CPFA_u on uniform: "), std::string::npos) << outcome.err;
  EXPECT_NE(outcome.err.find("done, 3/3"), std::string::npos) << outcome.err;
  EXPECT_EQ(outcome.err.find('\r'), std::string::npos);
  // The default interval keeps a short command quiet.
  outcome = forage("evaluate CPFA_u -d uniform --trials 1" + kSmall);
  EXPECT_EQ(outcome.err, "");
  outcome = forage("bench --quick --json", "FORAGE_PROGRESS_SECONDS=0");
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  EXPECT_NE(outcome.err.find("bench ("), std::string::npos) << outcome.err;
  EXPECT_NO_THROW(nlohmann::json::parse(outcome.out));  // stdout keeps only the JSON
  // The GA bench counts its trials: 10 genomes x 2 trials x 1 generation, at 1 and 2 threads.
  outcome = forage("bench --ga --quick --generations 1", "FORAGE_PROGRESS_SECONDS=0");
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  EXPECT_NE(outcome.err.find("bench --ga (trials): done, 40/40"), std::string::npos) << outcome.err;
  EXPECT_NE(outcome.out.find("2 thread(s):"), std::string::npos) << outcome.out;
}

}  // namespace
}  // namespace forage
