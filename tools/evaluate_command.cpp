// forage evaluate STRATEGY --distribution D: independent trials of one strategy.
#include <cstdio>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "analysis/statistics.hpp"
#include "core/atomic_file.hpp"
#include "core/progress_bar.hpp"
#include "evaluators/backend.hpp"
#include "evaluators/strategy_evaluation.hpp"
#include "tools/commands.hpp"
#include "tools/common_options.hpp"

namespace forage::tools {

namespace {

struct EvaluateOptions {
  std::string strategy;
  std::string distribution;
  ScenarioOptions scenario;
  int trials = 10;
  std::uint64_t seed = 1;
  int threads = 0;
  std::string csv;
  bool json = false;
};

std::vector<double> column(const std::vector<sim::RunResult>& results, double (*field)(const sim::RunResult&)) {
  std::vector<double> values;
  for (const auto& result : results) values.push_back(field(result));
  return values;
}

void print_summary(const EvaluateOptions& options, const sim::StrategyFile& file,
                   const std::vector<sim::RunResult>& results) {
  const auto delivered = column(results, [](const sim::RunResult& r) { return double(r.resources_delivered); });
  const auto collisions = column(results, [](const sim::RunResult& r) { return double(r.collisions); });
  const auto summary = analysis::summarise(delivered);
  fmt::print("{} on {} ({} trials, seed {})\n", file.name, options.distribution, results.size(), options.seed);
  fmt::print("  resources delivered: mean {:.2f}  SD {:.2f}  95% CI [{:.2f}, {:.2f}]  min {}  max {}\n", summary.mean,
             summary.sd, summary.ci95_low, summary.ci95_high, summary.min, summary.max);
  fmt::print("  collisions per run:  mean {:.1f}\n", analysis::summarise(collisions).mean);
  int uniform = 0, clustered = 0;
  for (const auto& result : results) uniform += result.uniform_strategy_choices, clustered += result.clustered_strategy_choices;
  if (uniform + clustered > 0)
    fmt::print("  ADMA choices:        CPFA_u {}  CPFA_c {}  (CPFA_u share {:.1f}%)\n", uniform, clustered,
               100.0 * uniform / (uniform + clustered));
}

nlohmann::json summary_json(const EvaluateOptions& options, const sim::StrategyFile& file,
                            const std::vector<sim::RunResult>& results) {
  const auto delivered = column(results, [](const sim::RunResult& r) { return double(r.resources_delivered); });
  const auto summary = analysis::summarise(delivered);
  nlohmann::json json = {{"strategy", file.name},    {"algorithm", sim::algorithm_name(file.strategy)},
                         {"distribution", options.distribution}, {"trials", results.size()},
                         {"seed", options.seed},     {"mean", summary.mean},
                         {"sd", summary.sd},         {"ci95_low", summary.ci95_low},
                         {"ci95_high", summary.ci95_high}, {"min", summary.min},
                         {"max", summary.max}};
  json["delivered"] = nlohmann::json::array();
  json["collisions"] = nlohmann::json::array();
  for (const auto& result : results) {
    json["delivered"].push_back(result.resources_delivered);
    json["collisions"].push_back(result.collisions);
  }
  return json;
}

int run_evaluate(const EvaluateOptions& options) {
  // Everything is read and checked before any trial runs or any file is written.
  const auto [file, distribution, scenario] =
      load_strategy_run_inputs(options.strategy, options.distribution, options.scenario);
  if (!options.csv.empty()) check_output_path(options.csv, "--csv");

  const auto runner = evaluators::make_trial_runner(options.threads);
  ProgressBar progress(fmt::format("{} on {}", file.name, options.distribution), options.trials);
  const auto results = evaluators::evaluate_strategy(scenario, file.strategy, distribution, options.trials,
                                                     options.seed, *runner, [&] { progress.advance(); });
  progress.finish();
  if (!options.csv.empty())
    write_file_atomically(options.csv, evaluators::trials_to_csv(evaluators::trial_seeds(options.seed, options.trials), results));
  if (options.json)
    fmt::print("{}\n", summary_json(options, file, results).dump());
  else
    print_summary(options, file, results);
  return 0;
}

}  // namespace

void add_evaluate_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<EvaluateOptions>();
  auto* command = app.add_subcommand("evaluate", "Run a strategy's trials on a distribution and summarise them");
  command->add_option("strategy", options->strategy,
                      "Strategy file (CPFA set, params/adma.yaml, params/ddsa.yaml) or a shipped name like CPFA_u")
      ->required();
  add_distribution_option(*command, options->distribution);
  add_scenario_options(*command, options->scenario);
  command->add_option("--trials,-n", options->trials, "Independent trials")->capture_default_str()->check(CLI::Range(2, 1000000));
  add_seed_option(*command, options->seed);
  add_threads_option(*command, options->threads);
  command->add_option("--csv", options->csv, "Write one row per trial to this CSV file");
  command->add_flag("--json", options->json, "Print the summary as one JSON object");
  command->callback([options, &action] { action = [options] { return run_evaluate(*options); }; });
}

}  // namespace forage::tools
