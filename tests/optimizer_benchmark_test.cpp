// The optimiser benchmark: entries parse, every run's best is re-scored on the
// common fresh seeds, summaries and curves are what they say, results do not
// depend on the thread count, and the CLI writes its report (tiny budgets:
// these test the machinery, not the optimisers).
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/input_error.hpp"
#include "evaluators/backend.hpp"
#include "evaluators/cpfa_problem.hpp"
#include "benchmarks/optimizer_benchmark.hpp"

namespace forage::evaluators {
namespace {

namespace fs = std::filesystem;

TEST(OptimizerBenchmark, EntriesParse) {
  const OptimizerEntry bare = parse_optimizer_entry("random", "--optimizer");
  EXPECT_EQ(bare.label, "random");
  EXPECT_EQ(bare.optimizer, "random");
  EXPECT_TRUE(bare.settings.empty());
  const OptimizerEntry nlopt = parse_optimizer_entry("nlopt:GN_ESCH", "--optimizer");
  EXPECT_EQ(nlopt.label, "nlopt:GN_ESCH");
  EXPECT_EQ(nlopt.optimizer, "nlopt:GN_ESCH");
  const OptimizerEntry variant = parse_optimizer_entry("ga-sbx=ga:crossover=sbx,sbx_eta=5", "--optimizer");
  EXPECT_EQ(variant.label, "ga-sbx");
  EXPECT_EQ(variant.optimizer, "ga");
  EXPECT_EQ(variant.settings, (std::vector<std::string>{"crossover=sbx", "sbx_eta=5"}));
  const OptimizerEntry labelled = parse_optimizer_entry("esch30=nlopt:GN_ESCH:population=30", "--optimizer");
  EXPECT_EQ(labelled.optimizer, "nlopt:GN_ESCH");
  EXPECT_EQ(labelled.settings, (std::vector<std::string>{"population=30"}));
  const OptimizerEntry pagmo = parse_optimizer_entry("pagmo:cmaes", "--optimizer");
  EXPECT_EQ(pagmo.label, "pagmo:cmaes");
  EXPECT_EQ(pagmo.optimizer, "pagmo:cmaes");
  EXPECT_TRUE(pagmo.settings.empty());
  const OptimizerEntry pagmo_variant = parse_optimizer_entry("cmaes-natural=pagmo:cmaes:encoding=natural", "--optimizer");
  EXPECT_EQ(pagmo_variant.label, "cmaes-natural");
  EXPECT_EQ(pagmo_variant.optimizer, "pagmo:cmaes");
  EXPECT_EQ(pagmo_variant.settings, (std::vector<std::string>{"encoding=natural"}));
  EXPECT_THROW(parse_optimizer_entry("pagmo:nsga9", "--optimizer"), InputError);
  EXPECT_THROW(parse_optimizer_entry("hillclimb", "--optimizer"), InputError);
  EXPECT_THROW(parse_optimizer_entry("=ga", "--optimizer"), InputError);
  EXPECT_THROW(parse_optimizer_entry("ga:crossover", "--optimizer"), InputError);
}

OptimizerBenchmarkSettings tiny_settings(int threads) {
  OptimizerBenchmarkSettings settings;
  settings.budget = budget_named("small");
  settings.scenario = sim::default_scenario();
  settings.scenario.duration = 60;
  settings.ga.population = 6;  // CMA-ES needs 5
  settings.ga.generations = 2;
  settings.ga.trials = 1;
  settings.ga.elites = 1;
  settings.distributions = {sim::Distribution::uniform};
  settings.seeds = 2;
  settings.rescore_trials = 3;
  for (const std::string text : {"ga", "random", "nlopt:GN_ESCH", "pagmo:cmaes"})
    settings.entries.push_back(parse_optimizer_entry(text, "test"));
  settings.references.push_back({"CPFA_u", sim::load_strategy(std::string(FORAGE_SOURCE_DIR) + "/params/CPFA_u.yaml").strategy});
  settings.threads = threads;
  return settings;
}

TEST(OptimizerBenchmark, EveryRunReScoredOnTheCommonSeedsAtAnyThreadCount) {
  const OptimizerBenchmarkSettings settings = tiny_settings(1);
  const OptimizerBenchmarkResult one = run_optimizer_benchmark(settings);
  const OptimizerBenchmarkResult two = run_optimizer_benchmark(tiny_settings(2));
  ASSERT_EQ(one.runs.size(), 8u);
  ASSERT_EQ(two.runs.size(), 8u);
  EXPECT_EQ(one.evaluations, (std::vector<double>{6, 12}));
  for (std::size_t i = 0; i < one.runs.size(); ++i) {
    EXPECT_EQ(one.runs[i].label, two.runs[i].label);
    EXPECT_EQ(one.runs[i].genome, two.runs[i].genome) << i;
    EXPECT_EQ(one.runs[i].rescored, two.runs[i].rescored) << i;
    EXPECT_EQ(one.runs[i].believed, two.runs[i].believed) << i;
    EXPECT_EQ(one.runs[i].evaluations, 12) << one.runs[i].label;
    ASSERT_EQ(one.runs[i].curve.size(), 2u);
    EXPECT_LE(one.runs[i].curve[0], one.runs[i].curve[1]);  // best so far never falls
  }
  // The re-scored value is the genome's mean over the published re-scoring seeds.
  const auto runner = make_trial_runner(1);
  CpfaProblem problem(settings.scenario, sim::Distribution::uniform, *runner);
  const OptimizerRun& run = one.runs[3];
  Eigen::MatrixXd genome = Eigen::Map<const Eigen::RowVectorXd>(run.genome.data(), 7);
  Eigen::MatrixXd scores;
  ga::evaluate_checked(problem, genome, benchmark_rescore_seeds(sim::Distribution::uniform, 3), scores);
  EXPECT_DOUBLE_EQ(run.rescored, scores.mean());

  ASSERT_EQ(one.summaries.size(), 4u);
  for (const auto& summary : one.summaries) {
    EXPECT_GE(summary.against_reference.p_two_tailed, 0.0);
    EXPECT_LE(summary.against_reference.p_two_tailed, 1.0);
    EXPECT_EQ(summary.curve_median.size(), 2u);
    EXPECT_LE(summary.curve_q1[1], summary.curve_median[1]);
    EXPECT_LE(summary.curve_median[1], summary.curve_q3[1]);
  }
  // The reference against itself: no difference.
  EXPECT_EQ(one.summaries[0].against_reference.superiority, 0.5);
  ASSERT_EQ(one.references.size(), 1u);
  EXPECT_EQ(one.references[0].name, "CPFA_u");
  // The table names every optimiser and the shipped strategy.
  const std::string table = optimizer_table_markdown(settings, one);
  for (const std::string name : {"| ga |", "| random |", "| nlopt:GN_ESCH |", "| pagmo:cmaes |", "CPFA_u on uniform"})
    EXPECT_NE(table.find(name), std::string::npos) << name << "\n" << table;
}

// Equal simulated hours: the GA with adaptive trials runs more (cheaper)
// generations and uh-cmaes runs until it has spent the budget's evaluations;
// both are also re-scored at the budget's generation count.
TEST(OptimizerBenchmark, CheaperGenerationsRunOnToTheBudgetsEvaluations) {
  OptimizerBenchmarkSettings settings = tiny_settings(2);
  settings.ga.generations = 4;
  settings.ga.trials = 2;  // budget: 6 x 4 x 2 = 48 evaluations a run
  settings.seeds = 2;
  settings.entries.clear();
  for (const std::string text : {"ga", "race=ga:adaptive_trials=1", "uh-cmaes"})
    settings.entries.push_back(parse_optimizer_entry(text, "test"));
  EXPECT_EQ(run_evaluation_budget(settings), 48);
  const OptimizerBenchmarkResult result = run_optimizer_benchmark(settings);
  ASSERT_EQ(result.runs.size(), 6u);
  for (const auto& run : result.runs) {
    if (run.label == "ga") {
      EXPECT_EQ(run.evaluations, 48);
      EXPECT_EQ(run.generations, 4);
      EXPECT_EQ(run.rescored_at_generations, run.rescored);  // the same genome
    } else if (run.label == "race") {
      // 6 on 1 trial, the fitter 3 on the second: 9 a generation, 5 generations.
      EXPECT_EQ(run.evaluations, 45);
      EXPECT_EQ(run.generations, 5);
    } else {
      // (6 + 2 re-evaluated) x n a generation, never more than 48 in all, and
      // within a generation's cost of them.
      EXPECT_LE(run.evaluations, 48);
      EXPECT_GE(run.evaluations, 48 - 8 * 8);
    }
  }
  const std::string table = optimizer_table_markdown(settings, result);
  EXPECT_NE(table.find("at 4 gen."), std::string::npos) << table;
  EXPECT_NE(table.find("Pairwise two-sided Mann-Whitney p on uniform"), std::string::npos) << table;
  // Runs taken from a journal are not run again, and give the same summaries.
  const OptimizerBenchmarkResult again =
      run_optimizer_benchmark(settings, [](const OptimizerRun&) { FAIL() << "a finished run ran again"; }, result.runs,
                              result.references);
  EXPECT_EQ(optimizer_table_markdown(settings, again), table);
}

TEST(OptimizerBenchmark, ABadEntrySettingIsRefusedBeforeAnyRun) {
  OptimizerBenchmarkSettings settings = tiny_settings(1);
  settings.entries.push_back(parse_optimizer_entry("odd=ga:no_such_key=1", "test"));
  EXPECT_THROW(run_optimizer_benchmark(settings), InputError);
  // A population pagmo's algorithm cannot run, named with the entry's label.
  settings = tiny_settings(1);
  settings.entries.push_back(parse_optimizer_entry("small-cmaes=pagmo:cmaes:population=4", "test"));
  try {
    run_optimizer_benchmark(settings, [](const OptimizerRun&) { FAIL() << "a run started"; });
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("small-cmaes pagmo:cmaes with population = 4"), std::string::npos)
        << error.what();
  }
}

int forage_status(const std::string& arguments, const fs::path& log) {
  const std::string command = std::string(FORAGE_BINARY) + " " + arguments + " > " + log.string() + " 2>&1";
  const int raw = std::system(command.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

TEST(OptimizerBenchmark, CommandWritesItsReportAndRefusesBadInput) {
  const fs::path base = fs::temp_directory_path() / ("forage_optimizer_bench_" + std::to_string(::getpid()));
  fs::remove_all(base);
  fs::create_directories(base);
  const fs::path out = base / "bench";
  const std::string tiny =
      " --seeds 2 --rescore-trials 2 --distributions uniform --set duration=30 --set population=6 "
      "--set generations=2 --set trials=1 --threads 2";
  const int status = forage_status(
      "bench --optimizers --optimizer ga --optimizer random --optimizer pagmo:cmaes" + tiny + " --out " + out.string(),
      base / "log");
  const std::string output = read_whole_file((base / "log").string());
  ASSERT_EQ(status, 0) << output;
  for (const std::string name : {"report.md", "runs.csv", "summary.json", "best_so_far_uniform.png"})
    EXPECT_TRUE(fs::exists(out / name)) << name;
  const std::string report = read_whole_file((out / "report.md").string());
  EXPECT_NE(report.find("| random |"), std::string::npos) << report;
  EXPECT_NE(report.find("| pagmo:cmaes |"), std::string::npos) << report;
  EXPECT_NE(report.find("forage bench --optimizers"), std::string::npos) << report;
  EXPECT_NE(output.find("Mann-Whitney"), std::string::npos) << output;
  // Provenance in every file (docs/outputs.md): version and commit, command, scenario overrides, strategy hashes.
  EXPECT_NE(report.find("commit "), std::string::npos) << report;
  EXPECT_NE(report.find("--set duration=30"), std::string::npos) << report;
  EXPECT_NE(report.find("CPFA_u.yaml xxh64:"), std::string::npos) << report;
  const std::string runs = read_whole_file((out / "runs.csv").string());
  EXPECT_EQ(runs.rfind("# forage ", 0), 0u) << runs;
  EXPECT_NE(runs.find("# command: "), std::string::npos) << runs;
  EXPECT_NE(runs.find("\ndistribution,optimizer,seed,"), std::string::npos) << runs;
  const std::string summary = read_whole_file((out / "summary.json").string());
  EXPECT_NE(summary.find("\"forage_commit\""), std::string::npos) << summary;

  const fs::path refused = base / "refused";
  EXPECT_EQ(forage_status("bench --optimizers --optimizer hillclimb" + tiny + " --out " + refused.string(), base / "log2"),
            2);
  EXPECT_NE(read_whole_file((base / "log2").string()).find("unknown optimizer 'hillclimb'"), std::string::npos);
  EXPECT_FALSE(fs::exists(refused));
  EXPECT_EQ(forage_status("bench --optimizers --budget huge" + tiny, base / "log3"), 2);
  fs::remove_all(base);
}

// Kill-safe: the journal keeps every finished run; the same command
// continues (here after the journal lost its last runs, as a kill in the
// middle of a run leaves it) and ends with the same results; other settings
// are refused by name.
TEST(OptimizerBenchmark, TheSameCommandContinuesAnInterruptedBenchmark) {
  const fs::path base = fs::temp_directory_path() / ("forage_optimizer_resume_" + std::to_string(::getpid()));
  fs::remove_all(base);
  fs::create_directories(base);
  const std::string command =
      "bench --optimizers --optimizer ga --optimizer race=ga:adaptive_trials=1 --seeds 2 --rescore-trials 2 "
      "--distributions uniform --set duration=30 --set population=6 --set generations=2 --set trials=2 --threads 2";
  ASSERT_EQ(forage_status(command + " --out " + (base / "straight").string(), base / "log1"), 0)
      << read_whole_file((base / "log1").string());
  const std::string first_log = read_whole_file((base / "log1").string());
  EXPECT_NE(first_log.find("Cost: 4 runs (0 already done"), std::string::npos) << first_log;
  EXPECT_NE(first_log.find("simulated hours"), std::string::npos) << first_log;
  EXPECT_NE(first_log.find("Estimated wall time"), std::string::npos) << first_log;

  // The interrupted directory: the journal with its first run only.
  const fs::path interrupted = base / "interrupted";
  fs::create_directories(interrupted);
  nlohmann::json journal = nlohmann::json::parse(read_whole_file((base / "straight" / "completed_runs.json").string()));
  ASSERT_EQ(journal["runs"].size(), 4u);
  auto& kept_runs = journal["runs"];
  kept_runs.erase(kept_runs.begin() + 1, kept_runs.end());
  write_file_atomically((interrupted / "completed_runs.json").string(), journal.dump());
  ASSERT_EQ(forage_status(command + " --out " + interrupted.string(), base / "log2"), 0)
      << read_whole_file((base / "log2").string());
  const std::string second_log = read_whole_file((base / "log2").string());
  EXPECT_NE(second_log.find("(1 already done"), std::string::npos) << second_log;
  const auto body = [](const fs::path& path) {  // without the # provenance lines (the command differs)
    const std::string text = read_whole_file(path.string());
    return text.substr(text.find("\ndistribution,"));
  };
  EXPECT_EQ(body(interrupted / "runs.csv"), body(base / "straight" / "runs.csv"));

  // Other settings: refused, nothing run, the journal untouched.
  const std::string before = read_whole_file((interrupted / "completed_runs.json").string());
  EXPECT_EQ(forage_status(command + " --set mutation_rate=0.5 --out " + interrupted.string(), base / "log3"), 2);
  const std::string refusal = read_whole_file((base / "log3").string());
  EXPECT_NE(refusal.find("started with other settings"), std::string::npos) << refusal;
  EXPECT_NE(refusal.find("mutation_rate: 0.5"), std::string::npos) << refusal;
  EXPECT_EQ(read_whole_file((interrupted / "completed_runs.json").string()), before);
  fs::remove_all(base);
}

}  // namespace
}  // namespace forage::evaluators
