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
#include "ga/uh_cmaes.hpp"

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

std::int64_t run_evaluation_budget(const OptimizerBenchmarkSettings& settings) {
  return static_cast<std::int64_t>(settings.ga.population) * settings.ga.generations * settings.ga.trials;
}

namespace {

// Optimisers whose generation can cost less than population x trials, so
// that they run on until they have spent the budget's evaluations.
bool stretches(const std::string& optimizer) { return optimizer == "ga" || optimizer == "uh-cmaes"; }

// The generation limit of a run: the entry's own for the fixed-cost
// optimisers; for the GA as many generations as the budget's evaluations pay
// for; for uh-cmaes a cap (it stops when it has spent them).
int run_generations(const OptimizerBenchmarkSettings& settings, const OptimizerEntry& entry,
                    const ga::GaSettings& ga_settings) {
  if (entry.optimizer == "ga")
    return static_cast<int>(std::max<std::int64_t>(
        ga_settings.generations, run_evaluation_budget(settings) / ga::evaluations_per_generation(ga_settings)));
  if (entry.optimizer == "uh-cmaes") return 8 * ga_settings.generations;
  return ga_settings.generations;
}

std::string definition_of(const OptimizerEntry& entry) {
  return entry.settings.empty() ? entry.optimizer : fmt::format("{}:{}", entry.optimizer, fmt::join(entry.settings, ","));
}

// The evaluations the next generation of a stretching optimiser will cost.
std::int64_t next_generation_cost(const OptimizerEntry& entry, const ga::GaState& state) {
  if (entry.optimizer == "uh-cmaes")
    return static_cast<std::int64_t>(state.settings.population + ga::uh_cmaes_reevaluated(state.settings.population)) *
           static_cast<std::int64_t>(std::ceil(ga::uh_cmaes_evaluations_per_candidate(state) - 1e-9));
  return ga::evaluations_per_generation(state.settings);
}

const OptimizerRun* find_run(const std::vector<OptimizerRun>& runs, const OptimizerEntry& entry,
                             sim::Distribution distribution, std::uint64_t seed) {
  for (const auto& run : runs)
    if (run.label == entry.label && run.definition == definition_of(entry) && run.distribution == distribution &&
        run.seed == seed)
      return &run;
  return nullptr;
}

}  // namespace

void check_optimizer_benchmark(const OptimizerBenchmarkSettings& settings) {
  if (settings.entries.empty()) throw InputError("--optimizer: no optimiser to benchmark");
  for (const auto& entry : settings.entries) {
    const ga::GaSettings ga_settings = entry_settings(settings, entry, 1);
    check_optimizer_population(entry.optimizer, ga_settings.population, "--optimizer " + entry.label);
    if (entry.optimizer != "ga" && ga_settings.adaptive_trials > 0)
      throw InputError(fmt::format("--optimizer {}: adaptive_trials is the GA's (optimizer ga) only", entry.label));
  }
}

int optimizer_benchmark_runs(const OptimizerBenchmarkSettings& settings) {
  return static_cast<int>(settings.distributions.size() * settings.entries.size()) * settings.seeds;
}

std::int64_t optimizer_benchmark_trials(const OptimizerBenchmarkSettings& settings,
                                        const std::vector<OptimizerRun>& completed) {
  std::int64_t trials = static_cast<std::int64_t>(settings.references.size() * settings.distributions.size()) *
                        settings.rescore_trials;
  for (const sim::Distribution distribution : settings.distributions)
    for (const auto& entry : settings.entries)
      for (int s = 1; s <= settings.seeds; ++s) {
        if (find_run(completed, entry, distribution, static_cast<std::uint64_t>(s))) continue;
        const ga::GaSettings ga_settings = entry_settings(settings, entry, static_cast<std::uint64_t>(s));
        const std::int64_t budget =
            stretches(entry.optimizer)
                ? run_evaluation_budget(settings) + optimizer_evaluations_per_generation(entry.optimizer, ga_settings)
                : static_cast<std::int64_t>(ga_settings.generations) *
                      optimizer_evaluations_per_generation(entry.optimizer, ga_settings);
        trials += budget + (stretches(entry.optimizer) ? 2 : 1) * settings.rescore_trials;
      }
  return trials;
}

std::vector<ReferenceScore> score_references(const OptimizerBenchmarkSettings& settings) {
  std::vector<ReferenceScore> scores;
  const auto runner = make_trial_runner(settings.threads);
  for (const sim::Distribution distribution : settings.distributions) {
    const std::vector<std::uint64_t> seeds = benchmark_rescore_seeds(distribution, settings.rescore_trials);
    for (const auto& reference : settings.references) {
      std::vector<TrialTask> tasks;
      for (const std::uint64_t seed : seeds) tasks.push_back({&reference.strategy, distribution, seed});
      const auto outcomes = runner->run(settings.scenario, tasks);
      std::vector<double> delivered;
      for (const auto& outcome : outcomes) delivered.push_back(static_cast<double>(outcome.resources_delivered));
      const analysis::Summary summary = analysis::summarise(delivered);
      scores.push_back({reference.name, distribution, summary.mean, summary.sd});
    }
  }
  return scores;
}

OptimizerBenchmarkResult run_optimizer_benchmark(const OptimizerBenchmarkSettings& settings,
                                                 const std::function<void(const OptimizerRun&)>& on_run,
                                                 const std::vector<OptimizerRun>& completed,
                                                 std::vector<ReferenceScore> references) {
  check_optimizer_benchmark(settings);

  OptimizerBenchmarkResult result;
  const std::int64_t per_generation = static_cast<std::int64_t>(settings.ga.population) * settings.ga.trials;
  for (int g = 1; g <= settings.ga.generations; ++g)
    result.evaluations.push_back(static_cast<double>(per_generation * g));
  const std::int64_t budget = run_evaluation_budget(settings);

  const auto runner = make_trial_runner(settings.threads);
  for (const sim::Distribution distribution : settings.distributions) {
    const std::vector<std::uint64_t> seeds = benchmark_rescore_seeds(distribution, settings.rescore_trials);
    CpfaProblem problem(settings.scenario, distribution, *runner);
    const auto rescore = [&](const ga::Genome& best) {
      Eigen::MatrixXd genome = best.transpose();
      Eigen::MatrixXd scores;
      ga::evaluate_checked(problem, genome, seeds, scores);
      return mean_of(scores);
    };
    for (const auto& entry : settings.entries) {
      for (int s = 1; s <= settings.seeds; ++s) {
        if (const OptimizerRun* done = find_run(completed, entry, distribution, static_cast<std::uint64_t>(s))) {
          result.runs.push_back(*done);
          continue;
        }
        ga::GaSettings ga_settings = entry_settings(settings, entry, static_cast<std::uint64_t>(s));
        const int genome_generations = ga_settings.generations;
        ga_settings.generations = run_generations(settings, entry, ga_settings);
        ga::GaState state = ga::GaState::start(ga_settings);
        // The best at the budget's generation count (equal genomes); a stretching
        // optimiser stops once it has spent the budget's evaluations.
        ga::Genome at_generations;
        run_optimizer(entry.optimizer, problem, state, [&](const ga::GaState& current) {
          if (current.generation == genome_generations) at_generations = current.best_genome;
          // Stop before a generation that would spend more than the budget.
          return !(stretches(entry.optimizer) && current.evaluations + next_generation_cost(entry, current) > budget);
        });
        if (at_generations.size() == 0) at_generations = state.best_genome;
        OptimizerRun run;
        run.label = entry.label;
        run.definition = definition_of(entry);
        run.distribution = distribution;
        run.seed = static_cast<std::uint64_t>(s);
        run.believed = state.best_fitness;
        run.evaluations = state.evaluations;
        run.generations = state.generation;
        run.genome.assign(state.best_genome.data(), state.best_genome.data() + state.best_genome.size());
        run.rescored = rescore(state.best_genome);
        run.rescored_at_generations = at_generations == state.best_genome ? run.rescored : rescore(at_generations);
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
  }
  result.references = references.empty() ? score_references(settings) : std::move(references);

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
      std::vector<double> at_generations, reference_at_generations;
      double hours = 0.0;
      for (const OptimizerRun* run : runs) {
        at_generations.push_back(run->rescored_at_generations);
        hours += static_cast<double>(run->evaluations) * settings.scenario.duration / 3600.0;
      }
      for (const OptimizerRun* run : runs_of(settings.entries.front().label, distribution))
        reference_at_generations.push_back(run->rescored_at_generations);
      const analysis::Summary at_generations_summary = analysis::summarise(at_generations);
      summary.at_generations_mean = at_generations_summary.mean;
      summary.at_generations_sd = at_generations_summary.sd;
      summary.at_generations_against_reference = analysis::mann_whitney_u(at_generations, reference_at_generations);
      summary.simulated_hours = runs.empty() ? 0.0 : hours / static_cast<double>(runs.size());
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

namespace {

const OptimizerSummary* summary_of(const OptimizerBenchmarkResult& result, const std::string& label,
                                   sim::Distribution distribution) {
  for (const auto& summary : result.summaries)
    if (summary.label == label && summary.distribution == distribution) return &summary;
  return nullptr;
}

// Per distribution, the two-sided Mann-Whitney p of every pair of optimisers'
// re-scored bests at equal simulated hours.
std::string pairwise_tests_markdown(const OptimizerBenchmarkSettings& settings, const OptimizerBenchmarkResult& result) {
  std::string text;
  for (const auto distribution : settings.distributions) {
    text += fmt::format("\nPairwise two-sided Mann-Whitney p on {} (re-scored bests at equal simulated hours; "
                        "the row's optimiser's A against the column's in brackets):\n\n|  |",
                        sim::distribution_name(distribution));
    std::string rule = "| --- |";
    for (const auto& entry : settings.entries) {
      text += " " + entry.label + " |";
      rule += " --- |";
    }
    text += "\n" + rule + "\n";
    for (const auto& row : settings.entries) {
      std::vector<double> a;
      for (const auto& run : result.runs)
        if (run.label == row.label && run.distribution == distribution) a.push_back(run.rescored);
      text += "| " + row.label + " |";
      for (const auto& column : settings.entries) {
        if (column.label == row.label) {
          text += " - |";
          continue;
        }
        std::vector<double> b;
        for (const auto& run : result.runs)
          if (run.label == column.label && run.distribution == distribution) b.push_back(run.rescored);
        const analysis::MannWhitneyResult test = analysis::mann_whitney_u(a, b);
        text += fmt::format(" {} ({:.2f}) |", analysis::format_p_value(test.p_two_tailed), test.superiority);
      }
      text += "\n";
    }
  }
  return text;
}

}  // namespace

std::string optimizer_table_markdown(const OptimizerBenchmarkSettings& settings,
                                     const OptimizerBenchmarkResult& result) {
  const std::string reference = settings.entries.front().label;
  std::string text = fmt::format(
      "Budget {}: population {} x {} generations x {} trials, {} s scenario ({:.1f} simulated hours a run); {} seeds; "
      "best re-scored on {} fresh trials.\nre-scored: the best after the run's simulated hours (every run the "
      "same; an optimiser whose generations cost less runs more of them); at {} gen.: the best after {} "
      "generations (equal genome counts); mean +- SD over seeds; p: two-sided Mann-Whitney U against {}; A: chance a "
      "run beats a {} run; believed: the optimiser's own figure; h: simulated hours a run.\n\n| optimiser |",
      settings.budget.name, settings.ga.population, settings.ga.generations, settings.ga.trials,
      settings.scenario.duration,
      static_cast<double>(run_evaluation_budget(settings)) * settings.scenario.duration / 3600.0, settings.seeds,
      settings.rescore_trials, settings.ga.generations, settings.ga.generations, reference, reference);
  std::string rule = "| --- |";
  for (const auto distribution : settings.distributions) {
    text += fmt::format(" {} re-scored | p | A | at {} gen. | p | believed | h |", sim::distribution_name(distribution),
                        settings.ga.generations);
    rule += " --- | --- | --- | --- | --- | --- | --- |";
  }
  text += "\n" + rule + "\n";
  for (const auto& entry : settings.entries) {
    text += "| " + entry.label + (entry.settings.empty() ? "" : " (" + fmt::format("{}", fmt::join(entry.settings, ", ")) + ")") + " |";
    for (const auto distribution : settings.distributions)
      if (const OptimizerSummary* summary = summary_of(result, entry.label, distribution)) {
        const bool is_reference = entry.label == reference;
        text += fmt::format(
            " {:.1f} +- {:.1f} | {} | {:.2f} | {:.1f} +- {:.1f} | {} | {:.1f} | {:.0f} |", summary->mean, summary->sd,
            is_reference ? "-" : analysis::format_p_value(summary->against_reference.p_two_tailed),
            summary->against_reference.superiority, summary->at_generations_mean, summary->at_generations_sd,
            is_reference ? "-" : analysis::format_p_value(summary->at_generations_against_reference.p_two_tailed),
            summary->believed_mean, summary->simulated_hours);
      }
    text += "\n";
  }
  std::string shipped;
  for (const auto& score : result.references)
    shipped += fmt::format("{}{} on {}: {:.1f} +- {:.1f}", shipped.empty() ? "" : "; ", score.name,
                           sim::distribution_name(score.distribution), score.mean, score.sd);
  if (!shipped.empty()) text += "\nShipped strategies on the same re-scoring trials (mean +- SD over trials): " + shipped + "\n";
  if (settings.entries.size() > 2) text += pairwise_tests_markdown(settings, result);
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
                                 {"exact", summary.against_reference.exact},
                                 {"rescored_at_generations_mean", summary.at_generations_mean},
                                 {"rescored_at_generations_sd", summary.at_generations_sd},
                                 {"at_generations_p_two_tailed", summary.at_generations_against_reference.p_two_tailed},
                                 {"simulated_hours_per_run", summary.simulated_hours}});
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
  std::string csv = provenance_comment(provenance) +
                    "distribution,optimizer,seed,believed,rescored,evaluations,simulated_hours,generations,"
                    "rescored_at_generations";
  for (const auto& gene : cpfa_genome_spec().genes()) csv += "," + gene.name;
  csv += "\n";
  for (const auto& run : result.runs) {
    csv += fmt::format("{},{},{},{},{},{},{},{},{}", sim::distribution_name(run.distribution), run.label, run.seed,
                       run.believed, run.rescored, run.evaluations,
                       static_cast<double>(run.evaluations) * settings.scenario.duration / 3600.0, run.generations,
                       run.rescored_at_generations);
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

std::string optimizer_benchmark_config_text(const OptimizerBenchmarkSettings& settings) {
  // Seeds, distributions and optimisers are not in it: every run is keyed by
  // them, so a continued benchmark may add runs (more seeds, another optimiser).
  return fmt::format("forage commit: {}\nrescore_trials: {}\n{}{}", forage_commit(), settings.rescore_trials,
                     ga::canonical_settings_text(settings.ga), sim::scenario_to_yaml(settings.scenario));
}

namespace {

nlohmann::json number_or_null(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); }

}  // namespace

void write_completed_runs(const std::string& path, const std::string& config_text,
                          const std::vector<OptimizerRun>& runs) {
  nlohmann::json json;
  json["config"] = config_text;
  json["runs"] = nlohmann::json::array();
  for (const auto& run : runs) {
    nlohmann::json curve = nlohmann::json::array();
    for (const double value : run.curve) curve.push_back(number_or_null(value));
    json["runs"].push_back({{"label", run.label},
                            {"definition", run.definition},
                            {"distribution", sim::distribution_name(run.distribution)},
                            {"seed", run.seed},
                            {"believed", run.believed},
                            {"rescored", run.rescored},
                            {"rescored_at_generations", run.rescored_at_generations},
                            {"evaluations", run.evaluations},
                            {"generations", run.generations},
                            {"genome", run.genome},
                            {"curve", curve}});
  }
  write_file_atomically(path, json.dump(1) + "\n");
}

std::vector<OptimizerRun> read_completed_runs(const std::string& path, const std::string& config_text) {
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(read_whole_file(path));
  } catch (const std::exception& error) {
    throw InputError(fmt::format("{}: not a benchmark journal ({}); move it away to start afresh", path, error.what()));
  }
  const std::string saved = json.value("config", std::string());
  if (saved != config_text) {
    // Name the first line that differs.
    std::size_t line = 1, at = 0;
    while (at < saved.size() && at < config_text.size() && saved[at] == config_text[at]) line += saved[at++] == '\n';
    const auto line_of = [](const std::string& text, std::size_t number) {
      std::size_t start = 0;
      for (std::size_t n = 1; n < number && start != std::string::npos; ++n) {
        start = text.find('\n', start);
        if (start != std::string::npos) ++start;
      }
      if (start == std::string::npos || start >= text.size()) return std::string("(nothing)");
      return text.substr(start, text.find('\n', start) - start);
    };
    throw InputError(fmt::format("{}: this benchmark was started with other settings (line {}: it has '{}', this "
                                 "command '{}'); nothing was run: use another --out, or the command that started it",
                                 path, line, line_of(saved, line), line_of(config_text, line)));
  }
  std::vector<OptimizerRun> runs;
  try {
    for (const auto& item : json.at("runs")) {
      OptimizerRun run;
      run.label = item.at("label").get<std::string>();
      run.definition = item.at("definition").get<std::string>();
      run.distribution = sim::parse_distribution(item.at("distribution").get<std::string>());
      run.seed = item.at("seed").get<std::uint64_t>();
      run.believed = item.at("believed").get<double>();
      run.rescored = item.at("rescored").get<double>();
      run.rescored_at_generations = item.at("rescored_at_generations").get<double>();
      run.evaluations = item.at("evaluations").get<std::int64_t>();
      run.generations = item.at("generations").get<int>();
      run.genome = item.at("genome").get<std::vector<double>>();
      for (const auto& value : item.at("curve"))
        run.curve.push_back(value.is_null() ? std::numeric_limits<double>::quiet_NaN() : value.get<double>());
      runs.push_back(std::move(run));
    }
  } catch (const nlohmann::json::exception& error) {
    throw InputError(fmt::format("{}: a run is unreadable ({}); move the file away to start afresh", path, error.what()));
  }
  return runs;
}

}  // namespace forage::evaluators
