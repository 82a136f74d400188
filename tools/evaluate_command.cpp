// forage evaluate STRATEGY --distribution D: independent trials of a strategy
// (or of every strategy in a directory) on one distribution.
#include <cstdio>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "analysis/statistics.hpp"
#include "core/atomic_file.hpp"
#include "core/build_info.hpp"
#include "core/input_error.hpp"
#include "core/progress_bar.hpp"
#include "core/random.hpp"
#include "evaluators/backend.hpp"
#include "evaluators/output_schema.hpp"
#include "evaluators/strategy_evaluation.hpp"
#include "sim/world.hpp"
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

struct Evaluated {
  sim::FoundStrategy strategy;
  std::vector<sim::RunResult> results;
};

std::vector<double> delivered_of(const std::vector<sim::RunResult>& results) {
  std::vector<double> values;
  for (const auto& result : results) values.push_back(result.resources_delivered);
  return values;
}

// The bootstrap seed of a summary: fixed by the run's seed, so output is reproducible.
analysis::Interval bootstrap_of(const std::vector<double>& delivered, std::uint64_t seed) {
  return analysis::bootstrap_mean_ci(delivered, derive_seed(seed, 0x424f4f54ULL));
}

std::string number_or_na(double value, int decimals) {
  return std::isfinite(value) ? fmt::format("{:.{}f}", value, decimals) : "n/a";
}

void print_summary(std::FILE* stream, const EvaluateOptions& options, const Evaluated& evaluated) {
  const auto& results = evaluated.results;
  const auto delivered = delivered_of(results);
  const auto summary = analysis::summarise(delivered);
  const auto ci = bootstrap_of(delivered, options.seed);
  double collisions = 0.0;
  for (const auto& result : results) collisions += result.collisions;
  fmt::print(stream, "{} on {} ({} trials, seed {})\n", evaluated.strategy.file.name, options.distribution,
             results.size(), options.seed);
  fmt::print(stream,
             "  resources delivered: mean {:.2f}  SD {}  95% CI [{:.2f}, {:.2f}] (bootstrap percentile)  median {}  "
             "min {}  max {}\n",
             summary.mean, number_or_na(summary.sd, 2), ci.low, ci.high, number_or_na(summary.median, 1), summary.min,
             summary.max);
  fmt::print(stream, "  collisions per run:  mean {:.1f}\n", collisions / static_cast<double>(results.size()));
  int uniform = 0, clustered = 0;
  for (const auto& result : results) uniform += result.uniform_strategy_choices, clustered += result.clustered_strategy_choices;
  if (uniform + clustered > 0)
    fmt::print(stream, "  ADMA choices:        CPFA_u {}  CPFA_c {}  (CPFA_u share {:.1f}%)\n", uniform, clustered,
               100.0 * uniform / (uniform + clustered));
}

nlohmann::json summary_json(const EvaluateOptions& options, const Evaluated& evaluated,
                            const std::vector<std::uint64_t>& seeds) {
  const auto& results = evaluated.results;
  const auto delivered = delivered_of(results);
  const auto summary = analysis::summarise(delivered);
  const auto ci = bootstrap_of(delivered, options.seed);
  const auto number = [](double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); };
  nlohmann::json json = {{"strategy", evaluated.strategy.file.name},
                         {"algorithm", sim::algorithm_name(evaluated.strategy.file.strategy)},
                         {"distribution", options.distribution},
                         {"trials", results.size()},
                         {"seed", options.seed},
                         {"mean", summary.mean},
                         {"sd", number(summary.sd)},
                         {"ci95_low", ci.low},
                         {"ci95_high", ci.high},
                         {"ci95_method", "bootstrap percentile, 10000 resamples"},
                         {"median", summary.median},
                         {"min", summary.min},
                         {"max", summary.max}};
  // Mean cumulative deliveries at the end of each minute.
  std::vector<double> mean_by_minute;
  for (const auto& result : results)
    for (std::size_t m = 0; m < result.delivered_by_minute.size(); ++m) {
      if (mean_by_minute.size() <= m) mean_by_minute.push_back(0.0);
      mean_by_minute[m] += result.delivered_by_minute[m] / static_cast<double>(results.size());
    }
  json["mean_delivered_by_minute"] = mean_by_minute;
  json["runs"] = nlohmann::json::array();
  for (std::size_t t = 0; t < results.size(); ++t)
    json["runs"].push_back(evaluators::run_json(options.distribution, evaluated.strategy.file.name,
                                                static_cast<int>(t), seeds[t], results[t]));
  return json;
}

int run_evaluate(const EvaluateOptions& options) {
  // Everything is read and checked before any trial runs or any file is written.
  const auto found = find_strategies_option(options.strategy);
  const auto distribution = sim::parse_distribution(options.distribution);
  Overrides overrides(options.scenario.settings);
  const auto scenario = load_scenario_options(options.scenario, overrides);
  overrides.reject_unused(sim::scenario_keys());
  const bool csv_to_stdout = options.csv == "-";
  if (csv_to_stdout && options.json)
    throw InputError("--csv - and --json both write to standard output; give --csv a file, or leave out one");
  if (!options.csv.empty() && !csv_to_stdout) check_output_path(options.csv, "--csv");
  check_before_trials(scenario, {distribution}, options.threads);
  for (const auto& strategy : found) sim::check_motion(scenario, strategy.file.strategy, strategy.path);

  const auto seeds = evaluators::trial_seeds(options.seed, options.trials);
  evaluators::OutputProvenance provenance;
  provenance.command = command_line();
  provenance.scenario_source = options.scenario.scenario_file.empty() ? "built-in default" : options.scenario.scenario_file;
  provenance.overrides = overrides.entries();
  provenance.scenario = scenario;
  provenance.seeds = fmt::format("trial t uses derive_seed({}, t) for every strategy", options.seed);
  for (const auto& strategy : found) provenance.strategies.push_back(evaluators::record_of(strategy));

  const auto runner = evaluators::make_trial_runner(options.threads);
  std::vector<Evaluated> evaluated;
  for (const auto& strategy : found) {
    ProgressBar progress(fmt::format("{} on {}", strategy.file.name, options.distribution), options.trials);
    auto results = evaluators::evaluate_strategy(scenario, strategy.file.strategy, distribution, options.trials,
                                                 options.seed, *runner, [&] { progress.advance(); });
    progress.finish();
    evaluated.push_back({strategy, std::move(results)});
  }

  if (!options.csv.empty()) {
    std::string csv = evaluators::provenance_comment(provenance) + evaluators::run_csv_header();
    for (const auto& entry : evaluated)
      for (std::size_t t = 0; t < entry.results.size(); ++t)
        csv += evaluators::run_csv_row(options.distribution, entry.strategy.file.name, static_cast<int>(t), seeds[t],
                                       entry.results[t]);
    if (csv_to_stdout) {
      std::fwrite(csv.data(), 1, csv.size(), stdout);
      std::fflush(stdout);
    } else {
      write_file_atomically(options.csv, csv);
    }
  }
  if (options.json) {
    nlohmann::json json;
    json["format"] = "forage-evaluation";
    json["provenance"] = evaluators::provenance_json(provenance);
    json["evaluations"] = nlohmann::json::array();
    for (const auto& entry : evaluated) json["evaluations"].push_back(summary_json(options, entry, seeds));
    fmt::print("{}\n", json.dump());
  } else {
    // With the CSV on standard output the summary goes to standard error.
    for (const auto& entry : evaluated) print_summary(csv_to_stdout ? stderr : stdout, options, entry);
  }
  return 0;
}

}  // namespace

void add_evaluate_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<EvaluateOptions>();
  auto* command = app.add_subcommand("evaluate", "Run a strategy's trials on a distribution and summarise them");
  command->add_option("strategy", options->strategy,
                      "Strategy: a name in the strategy library (CPFA_u, adma, ddsa, ...), a strategy file, or a "
                      "directory (every strategy file in it, each on the same seeds)")
      ->required();
  add_distribution_option(*command, options->distribution);
  add_scenario_options(*command, options->scenario);
  command->add_option("--trials,-n", options->trials, "Independent trials")->capture_default_str()->check(CLI::Range(1, 1000000));
  add_seed_option(*command, options->seed);
  add_threads_option(*command, options->threads);
  command->add_option("--csv", options->csv, "Write one row per trial to this CSV file ('-': standard output)");
  command->add_flag("--json", options->json,
                    "Print the summary, every run and the deliveries per minute as one JSON object on standard output");
  command->callback([options, &action] { action = [options] { return run_evaluate(*options); }; });
}

}  // namespace forage::tools
