// The optimiser benchmark (forage bench --optimizers): every optimiser at the same budget, re-scored on fresh seeds.
#include "benchmarks/optimizer_benchmark.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "analysis/plots.hpp"
#include "core/atomic_file.hpp"
#include "core/build_info.hpp"
#include "core/input_error.hpp"
#include "core/random.hpp"
#include "evaluators/backend.hpp"
#include "evaluators/cpfa_problem.hpp"
#include "optimisers/evolution_run.hpp"

namespace forage::evaluators {

namespace fs = std::filesystem;

OptimizerEntry parse_optimizer_entry(const std::string& text, const std::string& where) {
  OptimizerEntry entry;
  std::string rest = text;
  const std::size_t equals = text.find('=');
  const std::size_t colon = text.find(':');
  // "LABEL=..." when the first '=' comes before any ':' (a bare "nlopt:GN_ESCH" has none).
  if (equals != std::string::npos && (colon == std::string::npos || equals < colon)) {
    entry.label = text.substr(0, equals);
    rest = text.substr(equals + 1);
    if (entry.label.empty()) throw InputError(fmt::format("{} '{}': the label before '=' is empty", where, text));
  }
  // The optimizer is "ga", "random", "nlopt:NAME" or "pagmo:NAME"; settings follow a ':' after it.
  const bool prefixed = rest.rfind("nlopt:", 0) == 0 || rest.rfind("pagmo:", 0) == 0;
  const std::size_t settings_at = rest.find(':', prefixed ? 6 : 0);
  entry.optimizer = rest.substr(0, settings_at);
  check_optimizer(entry.optimizer, where);
  if (settings_at != std::string::npos) {
    const std::string list = rest.substr(settings_at + 1);
    std::size_t start = 0;
    while (start <= list.size()) {
      std::size_t end = list.find(',', start);
      if (end == std::string::npos) end = list.size();
      const std::string item = list.substr(start, end - start);
      if (item.find('=') == std::string::npos)
        throw InputError(fmt::format("{} '{}': '{}' is not key=value", where, text, item));
      entry.settings.push_back(item);
      start = end + 1;
    }
  }
  if (entry.label.empty()) entry.label = entry.optimizer;
  return entry;
}

Budget budget_named(const std::string& name) {
  if (name == "small") return {"small", 20, 15, 4, 900};
  if (name == "paper") return {"paper", 100, 30, 8, 900};
  throw InputError(fmt::format("--budget '{}': expected small or paper", name));
}

namespace {
// The re-scoring stream's seed ("rescore1" in ASCII), plus the distribution's index.
constexpr std::uint64_t kRescoreStreamBase = 0x7265'7363'6f72'6531ULL;
}  // namespace

std::vector<std::uint64_t> benchmark_rescore_seeds(sim::Distribution distribution, int count) {
  // A stream of its own: no optimiser seeds its Random with this constant.
  Random random(kRescoreStreamBase + static_cast<std::uint64_t>(distribution));
  std::vector<std::uint64_t> seeds(static_cast<std::size_t>(count));
  for (auto& seed : seeds) seed = random.next();
  return seeds;
}

namespace {

ga::GaSettings entry_settings(const OptimizerBenchmarkSettings& settings, const OptimizerEntry& entry,
                              std::uint64_t seed) {
  Overrides overrides(entry.settings);
  ga::GaSettings result =
      ga::load_ga_settings_text(ga::canonical_settings_text(settings.ga), "the benchmark's GA settings", &overrides);
  try {
    overrides.reject_unused(ga::ga_setting_keys());
  } catch (const InputError& error) {
    throw InputError(fmt::format("--optimizer {}: {}", entry.label, error.what()));
  }
  result.seed = seed;
  return result;
}

double mean_of(const Eigen::MatrixXd& scores) {
  Eigen::VectorXd fitness;
  ga::mean_fitness(scores, fitness);
  return fitness(0);
}

// Per generation, the median and quartiles over runs (type 7).
void summarise_curves(const std::vector<const OptimizerRun*>& runs, std::size_t points, OptimizerSummary& summary) {
  for (std::size_t k = 0; k < points; ++k) {
    std::vector<double> values;
    for (const OptimizerRun* run : runs)
      if (k < run->curve.size() && std::isfinite(run->curve[k])) values.push_back(run->curve[k]);
    if (values.empty()) {
      for (auto* curve : {&summary.curve_median, &summary.curve_q1, &summary.curve_q3})
        curve->push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    std::sort(values.begin(), values.end());
    summary.curve_median.push_back(analysis::quantile_sorted(values, 0.5));
    summary.curve_q1.push_back(analysis::quantile_sorted(values, 0.25));
    summary.curve_q3.push_back(analysis::quantile_sorted(values, 0.75));
  }
}

// The head of report.md: command, forage version and commit, seeds, scenario, shipped strategies' files.
std::string report_head(const OutputProvenance& provenance) {
  std::string text = fmt::format("- command: `{}`\n- forage {}, commit {}\n- seeds: {}\n- scenario ({}):",
                                 provenance.command, forage_version(), forage_commit(), provenance.seeds,
                                 provenance.scenario_source);
  for (const auto& [key, value] : provenance.overrides) text += fmt::format(" --set {}={}", key, value);
  text += "\n";
  for (const auto& strategy : provenance.strategies) {
    text += fmt::format("- strategy {} ({}):", strategy.name, strategy.algorithm);
    for (std::size_t i = 0; i < strategy.files.size(); ++i)
      text += fmt::format(" {} {}", strategy.files[i], i < strategy.hashes.size() ? strategy.hashes[i] : "");
    text += "\n";
  }
  return text + "\n```yaml\n" + sim::scenario_to_yaml(provenance.scenario) + "```\n";
}

}  // namespace

OptimizerBenchmarkResult run_optimizer_benchmark(const OptimizerBenchmarkSettings& settings,
                                                 const std::function<void(const OptimizerRun&)>& on_run) {
  if (settings.entries.empty()) throw InputError("--optimizer: no optimiser to benchmark");
  // Bad settings, and populations pagmo cannot run, are refused before any run.
  for (const auto& entry : settings.entries)
    check_optimizer_population(entry.optimizer, entry_settings(settings, entry, 1).population,
                               "--optimizer " + entry.label);

  OptimizerBenchmarkResult result;
  const std::int64_t per_generation = static_cast<std::int64_t>(settings.ga.population) * settings.ga.trials;
  for (int g = 1; g <= settings.ga.generations; ++g)
    result.evaluations.push_back(static_cast<double>(per_generation * g));

  const auto runner = make_trial_runner(settings.threads);
  for (const sim::Distribution distribution : settings.distributions) {
    const std::vector<std::uint64_t> seeds = benchmark_rescore_seeds(distribution, settings.rescore_trials);
    CpfaProblem problem(settings.scenario, distribution, *runner);
    for (const auto& entry : settings.entries) {
      for (int s = 1; s <= settings.seeds; ++s) {
        const ga::GaSettings ga_settings = entry_settings(settings, entry, static_cast<std::uint64_t>(s));
        ga::GaState state = ga::GaState::start(ga_settings);
        run_optimizer(entry.optimizer, problem, state);
        OptimizerRun run;
        run.label = entry.label;
        run.distribution = distribution;
        run.seed = static_cast<std::uint64_t>(s);
        run.believed = state.best_fitness;
        run.evaluations = state.evaluations;
        run.genome.assign(state.best_genome.data(), state.best_genome.data() + state.best_genome.size());
        Eigen::MatrixXd genome = state.best_genome.transpose();
        Eigen::MatrixXd scores;
        ga::evaluate_checked(problem, genome, seeds, scores);
        run.rescored = mean_of(scores);
        // Best so far on the generation grid: the last history row at or before each point.
        double running = -std::numeric_limits<double>::infinity();
        std::size_t row = 0;
        for (const double x : result.evaluations) {
          while (row < state.history.size() && static_cast<double>(state.history[row].evaluations) <= x) {
            running = std::max(running, state.history[row].best);
            ++row;
          }
          run.curve.push_back(std::isfinite(running) ? running : std::numeric_limits<double>::quiet_NaN());
        }
        if (on_run) on_run(run);
        result.runs.push_back(std::move(run));
      }
    }
    for (const auto& reference : settings.references) {
      std::vector<TrialTask> tasks;
      for (const std::uint64_t seed : seeds) tasks.push_back({&reference.strategy, distribution, seed});
      const auto outcomes = runner->run(settings.scenario, tasks);
      std::vector<double> delivered;
      for (const auto& outcome : outcomes) delivered.push_back(static_cast<double>(outcome.resources_delivered));
      const analysis::Summary summary = analysis::summarise(delivered);
      result.references.push_back({reference.name, distribution, summary.mean, summary.sd});
    }
  }

  const auto runs_of = [&](const std::string& label, sim::Distribution distribution) {
    std::vector<const OptimizerRun*> selected;
    for (const auto& run : result.runs)
      if (run.label == label && run.distribution == distribution) selected.push_back(&run);
    return selected;
  };
  for (const sim::Distribution distribution : settings.distributions) {
    std::vector<double> reference;
    for (const OptimizerRun* run : runs_of(settings.entries.front().label, distribution))
      reference.push_back(run->rescored);
    for (const auto& entry : settings.entries) {
      OptimizerSummary summary;
      summary.label = entry.label;
      summary.distribution = distribution;
      const auto runs = runs_of(entry.label, distribution);
      std::vector<double> rescored, believed;
      for (const OptimizerRun* run : runs) {
        rescored.push_back(run->rescored);
        believed.push_back(run->believed);
      }
      const analysis::Summary rescored_summary = analysis::summarise(rescored);
      summary.mean = rescored_summary.mean;
      summary.sd = rescored_summary.sd;
      summary.believed_mean = analysis::summarise(believed).mean;
      summary.against_reference = analysis::mann_whitney_u(rescored, reference);
      summarise_curves(runs, result.evaluations.size(), summary);
      result.summaries.push_back(std::move(summary));
    }
  }
  return result;
}

std::string optimizer_table_markdown(const OptimizerBenchmarkSettings& settings,
                                     const OptimizerBenchmarkResult& result) {
  const std::string reference = settings.entries.front().label;
  std::string text = fmt::format(
      "Budget {}: population {} x {} generations x {} trials, {} s scenario; {} seeds; best re-scored on {} fresh "
      "trials.\nre-scored best: mean +- SD over seeds; believed: the optimiser's own figure; p: two-sided "
      "Mann-Whitney U against {}; A: chance a run beats a {} run.\n\n| optimiser |",
      settings.budget.name, settings.ga.population, settings.ga.generations, settings.ga.trials,
      settings.scenario.duration, settings.seeds, settings.rescore_trials, reference, reference);
  std::string rule = "| --- |";
  for (const auto distribution : settings.distributions) {
    text += fmt::format(" {} re-scored | believed | p | A |", sim::distribution_name(distribution));
    rule += " --- | --- | --- | --- |";
  }
  text += "\n" + rule + "\n";
  for (const auto& entry : settings.entries) {
    text += "| " + entry.label + (entry.settings.empty() ? "" : " (" + fmt::format("{}", fmt::join(entry.settings, ", ")) + ")") + " |";
    for (const auto distribution : settings.distributions)
      for (const auto& summary : result.summaries)
        if (summary.label == entry.label && summary.distribution == distribution)
          text += fmt::format(" {:.1f} +- {:.1f} | {:.1f} | {} | {:.2f} |", summary.mean, summary.sd,
                              summary.believed_mean,
                              entry.label == reference ? "-" : analysis::format_p_value(summary.against_reference.p_two_tailed),
                              summary.against_reference.superiority);
    text += "\n";
  }
  std::string shipped;
  for (const auto& score : result.references)
    shipped += fmt::format("{}{} on {}: {:.1f} +- {:.1f}", shipped.empty() ? "" : "; ", score.name,
                           sim::distribution_name(score.distribution), score.mean, score.sd);
  if (!shipped.empty()) text += "\nShipped strategies on the same re-scoring trials (mean +- SD over trials): " + shipped + "\n";
  return text;
}

OutputProvenance optimizer_benchmark_provenance(const std::string& command, const OptimizerBenchmarkSettings& settings) {
  OutputProvenance provenance;
  provenance.command = command;
  provenance.scenario_source = settings.scenario_source;
  provenance.overrides = settings.overrides;
  provenance.scenario = settings.scenario;
  provenance.seeds = fmt::format(
      "run s (1..{}) of every optimiser uses GA seed s; the re-scoring trials of distribution D (the same for every "
      "optimiser, run and shipped strategy) are the first {} numbers of xoshiro256** seeded {:#x} + the index of D in "
      "uniform, clustered, powerlaw, jumble, mystery",
      settings.seeds, settings.rescore_trials, kRescoreStreamBase);
  for (const auto& reference : settings.references) provenance.strategies.push_back(reference.record);
  return provenance;
}

nlohmann::json optimizer_results_json(const OptimizerBenchmarkResult& result) {
  nlohmann::json json;
  for (const auto& summary : result.summaries)
    json["summaries"].push_back({{"optimizer", summary.label},
                                 {"distribution", sim::distribution_name(summary.distribution)},
                                 {"rescored_mean", summary.mean},
                                 {"rescored_sd", summary.sd},
                                 {"believed_mean", summary.believed_mean},
                                 {"mann_whitney_u", summary.against_reference.u},
                                 {"superiority", summary.against_reference.superiority},
                                 {"p_two_tailed", summary.against_reference.p_two_tailed},
                                 {"exact", summary.against_reference.exact}});
  for (const auto& score : result.references)
    json["shipped"].push_back({{"strategy", score.name},
                               {"distribution", sim::distribution_name(score.distribution)},
                               {"mean", score.mean},
                               {"sd", score.sd}});
  return json;
}

void write_optimizer_benchmark(const std::string& directory, const std::string& command,
                               const OptimizerBenchmarkSettings& settings, const OptimizerBenchmarkResult& result) {
  fs::create_directories(directory);
  const fs::path dir(directory);
  const OutputProvenance provenance = optimizer_benchmark_provenance(command, settings);
  // runs.csv: one row per run.
  std::string csv = provenance_comment(provenance) + "distribution,optimizer,seed,believed,rescored,evaluations";
  for (const auto& gene : cpfa_genome_spec().genes()) csv += "," + gene.name;
  csv += "\n";
  for (const auto& run : result.runs) {
    csv += fmt::format("{},{},{},{},{},{}", sim::distribution_name(run.distribution), run.label, run.seed, run.believed,
                       run.rescored, run.evaluations);
    for (const double value : run.genome) csv += fmt::format(",{}", value);
    csv += "\n";
  }
  write_file_atomically((dir / "runs.csv").string(), csv);

  nlohmann::json json;
  json["provenance"] = provenance_json(provenance);
  json["command"] = command;
  json["budget"] = {{"name", settings.budget.name},
                    {"population", settings.ga.population},
                    {"generations", settings.ga.generations},
                    {"trials", settings.ga.trials}};
  json["scenario"] = sim::scenario_to_yaml(settings.scenario);
  json["ga_settings"] = ga::canonical_settings_text(settings.ga);
  json["seeds"] = settings.seeds;
  json["rescore_trials"] = settings.rescore_trials;
  json["reference"] = settings.entries.front().label;
  for (const auto& entry : settings.entries)
    json["optimizers"].push_back({{"label", entry.label}, {"optimizer", entry.optimizer}, {"settings", entry.settings}});
  json.update(optimizer_results_json(result));
  write_file_atomically((dir / "summary.json").string(), json.dump(2) + "\n");

  write_file_atomically((dir / "report.md").string(),
                        fmt::format("# Optimiser benchmark\n\n{}\n{}", report_head(provenance),
                                    optimizer_table_markdown(settings, result)));

  for (const auto distribution : settings.distributions) {
    std::vector<analysis::Series> series;
    for (const auto& summary : result.summaries)
      if (summary.distribution == distribution)
        series.push_back({summary.label, summary.curve_median, summary.curve_q1, summary.curve_q3});
    analysis::line_plot(
        fmt::format("Best so far on {} (median, quartile band; {} seeds)", sim::distribution_name(distribution),
                    settings.seeds),
        "evaluations (genome x trial)", "best fitness so far (the optimiser's own)", result.evaluations, series,
        (dir / fmt::format("best_so_far_{}.png", sim::distribution_name(distribution))).string());
  }
}

}  // namespace forage::evaluators
