// The comparison protocol: the trial plan (same placements run by run) and its summary statistics.
#include "core/text.hpp"
#include "comparison/comparison.hpp"

#include <algorithm>
#include <cctype>
#include <limits>
#include <stdexcept>

#include "core/input_error.hpp"
#include "core/interruption.hpp"
#include "core/random.hpp"
#include "evaluators/strategy_evaluation.hpp"

namespace forage::evaluators {

namespace {


bool is_basic(sim::Distribution distribution) {
  return distribution == sim::Distribution::uniform || distribution == sim::Distribution::clustered ||
         distribution == sim::Distribution::powerlaw;
}

std::vector<double> delivered_of(const std::vector<const ComparisonRun*>& runs) {
  std::vector<double> values;
  values.reserve(runs.size());
  for (const auto* run : runs) values.push_back(run->result.resources_delivered);
  return values;
}

}  // namespace

std::size_t reference_index(const std::vector<ComparisonAlgorithm>& algorithms) {
  const auto named = std::find_if(algorithms.begin(), algorithms.end(),
                                  [](const ComparisonAlgorithm& a) { return a.name == kComparisonReference; });
  if (named != algorithms.end()) return static_cast<std::size_t>(named - algorithms.begin());
  const auto adma = std::find_if(algorithms.begin(), algorithms.end(), [](const ComparisonAlgorithm& a) {
    return std::holds_alternative<sim::AdmaSettings>(a.strategy);
  });
  return adma == algorithms.end() ? 0 : static_cast<std::size_t>(adma - algorithms.begin());
}

std::vector<std::string> parse_name_list(const std::string& list, const std::vector<std::string>& known,
                                         const std::string& option) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = list.find(',', start);
    const std::string item = trim(list.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (item.empty())
      throw InputError(option + " \"" + list + "\": an empty name; give a comma-separated list of " + joined(known));
    const auto match = std::find_if(known.begin(), known.end(),
                                    [&](const std::string& name) { return lower(name) == lower(item); });
    if (match == known.end()) {
      const std::string suggestion = closest_match(item, known.data(), known.size());
      throw InputError(option + ": unknown name \"" + item + "\"" +
                       (suggestion.empty() ? "" : " (did you mean " + suggestion + "?)") + "; known: " +
                       joined(known));
    }
    if (std::find(names.begin(), names.end(), *match) != names.end())
      throw InputError(option + ": " + *match + " is listed twice");
    names.push_back(*match);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return names;
}

std::uint64_t distribution_seed(std::uint64_t seed, sim::Distribution distribution) {
  // Spelled out so that reordering the enum cannot change published seeds.
  std::uint64_t index = 0;
  switch (distribution) {
    case sim::Distribution::uniform: index = 0; break;
    case sim::Distribution::clustered: index = 1; break;
    case sim::Distribution::powerlaw: index = 2; break;
    case sim::Distribution::jumble: index = 3; break;
    case sim::Distribution::mystery: index = 4; break;
  }
  return derive_seed(seed, index);
}

std::vector<const ComparisonRun*> ComparisonResults::runs_of(std::size_t distribution, std::size_t algorithm,
                                                             const ComparisonPlan& plan) const {
  // Runs are stored distribution-major, then algorithm, then run.
  const std::size_t per_algorithm = static_cast<std::size_t>(plan.runs);
  const std::size_t first = (distribution * plan.algorithms.size() + algorithm) * per_algorithm;
  if (first + per_algorithm > runs.size()) throw std::out_of_range("ComparisonResults::runs_of: no such runs");
  std::vector<const ComparisonRun*> selected;
  for (std::size_t i = 0; i < per_algorithm; ++i) selected.push_back(&runs[first + i]);
  return selected;
}

ComparisonResults comparison_trials(const ComparisonPlan& plan) {
  if (plan.distributions.empty() || plan.algorithms.empty())
    throw std::invalid_argument("run_comparison: no distributions or no algorithms");
  if (plan.runs < 2) throw std::invalid_argument("run_comparison: at least 2 runs are needed for the statistics");
  ComparisonResults results;
  results.runs.reserve(plan.distributions.size() * plan.algorithms.size() * static_cast<std::size_t>(plan.runs));
  for (const auto distribution : plan.distributions) {
    const auto seeds = trial_seeds(distribution_seed(plan.seed, distribution), plan.runs);
    for (std::size_t algorithm = 0; algorithm < plan.algorithms.size(); ++algorithm)
      for (int run = 0; run < plan.runs; ++run) {
        // A plan of millions takes seconds to lay out: a signal must not wait for it.
        if (run % 16384 == 0) throw_if_interrupted();
        results.runs.push_back({distribution, algorithm, run, seeds[static_cast<std::size_t>(run)], {}});
      }
  }
  return results;
}

std::size_t FinishedTrials::count() const {
  return static_cast<std::size_t>(std::count_if(done.begin(), done.end(), [](char d) { return d != 0; }));
}

ComparisonResults run_comparison(const sim::Scenario& scenario, const ComparisonPlan& plan, TrialRunner& runner,
                                 const std::function<void()>& on_trial_done, FinishedTrials* finished,
                                 const std::function<void(const FinishedTrials&)>& save) {
  ComparisonResults results = comparison_trials(plan);
  const std::size_t total = results.runs.size();
  FinishedTrials local;
  FinishedTrials& so_far = finished ? *finished : local;
  if (so_far.results.size() != total || so_far.done.size() != total) {
    so_far.results.assign(total, {});
    so_far.done.assign(total, 0);
  }
  throw_if_interrupted();
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < total; ++i)
    if (!so_far.done[i]) pending.push_back(i);
  // Slices of about a twentieth: few enough that the workers stay busy, many
  // enough that a kill -9 loses little.
  const std::size_t slice = std::max<std::size_t>(4 * static_cast<std::size_t>(std::max(1, runner.workers())),
                                                  (total + 19) / 20);
  for (std::size_t start = 0; start < pending.size(); start += slice) {
    const std::size_t end = std::min(pending.size(), start + slice);
    std::vector<TrialTask> tasks;
    for (std::size_t k = start; k < end; ++k) {
      const ComparisonRun& run = results.runs[pending[k]];
      tasks.push_back({&plan.algorithms[run.algorithm].strategy, run.distribution, run.seed});
    }
    try {
      const auto outcomes = runner.run(scenario, tasks, on_trial_done);
      if (outcomes.size() != tasks.size()) throw std::runtime_error("run_comparison: the trial runner lost results");
      for (std::size_t k = start; k < end; ++k) {
        so_far.results[pending[k]] = outcomes[k - start];
        so_far.done[pending[k]] = 1;
      }
    } catch (const TrialsInterrupted& interrupted) {
      for (std::size_t k = start; k < end; ++k)
        if (k - start < interrupted.done.size() && interrupted.done[k - start]) {
          so_far.results[pending[k]] = interrupted.results[k - start];
          so_far.done[pending[k]] = 1;
        }
      if (save) save(so_far);
      throw;
    }
    if (save) save(so_far);
  }
  for (std::size_t i = 0; i < total; ++i) results.runs[i].result = so_far.results[i];
  return results;
}

namespace {

// Bootstrap seeds: fixed by the plan's seed, the distribution and the pair
// compared, so a report is reproducible.
std::uint64_t bootstrap_seed(std::uint64_t seed, std::size_t distribution, std::size_t a, std::size_t b) {
  return derive_seed(derive_seed(seed, 0x424f4f54ULL /* "BOOT" */), (distribution * 1000 + a) * 1000 + b);
}

// Holm-adjusted Wilcoxon p of every algorithm against `against` (NaN for it).
std::vector<double> wilcoxon_holm_against(const std::vector<std::vector<double>>& delivered, std::size_t against) {
  std::vector<double> p(delivered.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t a = 0; a < delivered.size(); ++a)
    if (a != against) p[a] = analysis::wilcoxon_signed_rank(delivered[a], delivered[against]).p_two_tailed;
  return analysis::holm_adjust(p);
}

}  // namespace

ComparisonStatistics compare_statistics(const ComparisonPlan& plan, const ComparisonResults& results, double alpha) {
  ComparisonStatistics statistics;
  statistics.alpha = alpha;
  statistics.reference_index = reference_index(plan.algorithms);
  statistics.reference = plan.algorithms.at(statistics.reference_index).name;
  const std::size_t reference = statistics.reference_index;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  for (std::size_t d = 0; d < plan.distributions.size(); ++d) {
    DistributionStatistics row;
    row.distribution = plan.distributions[d];
    std::vector<std::vector<double>> delivered;
    for (std::size_t a = 0; a < plan.algorithms.size(); ++a) delivered.push_back(delivered_of(results.runs_of(d, a, plan)));
    std::vector<double> paired_p(plan.algorithms.size(), kNaN), wilcoxon_p(plan.algorithms.size(), kNaN);
    for (std::size_t a = 0; a < plan.algorithms.size(); ++a) {
      AlgorithmStatistics algorithm;
      algorithm.algorithm = plan.algorithms[a].name;
      algorithm.delivered = analysis::summarise(delivered[a]);
      algorithm.bootstrap_ci95 = analysis::bootstrap_mean_ci(delivered[a], bootstrap_seed(plan.seed, d, a, a),
                                                             statistics.bootstrap_replicates);
      if (a != reference) {
        algorithm.against_reference = analysis::welch_t_test(delivered[a], delivered[reference]);
        algorithm.paired_t = analysis::paired_t_test(delivered[a], delivered[reference]);
        algorithm.wilcoxon = analysis::wilcoxon_signed_rank(delivered[a], delivered[reference]);
        algorithm.difference = analysis::paired_mean_difference(
            delivered[a], delivered[reference], bootstrap_seed(plan.seed, d, a, reference),
            statistics.bootstrap_replicates);
        paired_p[a] = algorithm.paired_t->p_two_tailed;
        wilcoxon_p[a] = algorithm.wilcoxon->p_two_tailed;
      }
      if (a > 0 && algorithm.delivered.mean > row.algorithms[row.best].delivered.mean) row.best = a;
      row.algorithms.push_back(std::move(algorithm));
    }
    const auto paired_holm = analysis::holm_adjust(paired_p);
    const auto wilcoxon_holm = analysis::holm_adjust(wilcoxon_p);
    const auto against_best = wilcoxon_holm_against(delivered, row.best);
    for (std::size_t a = 0; a < row.algorithms.size(); ++a) {
      row.algorithms[a].paired_t_holm = paired_holm[a];
      row.algorithms[a].wilcoxon_holm = wilcoxon_holm[a];
      row.algorithms[a].wilcoxon_against_best_holm = against_best[a];
      if (a != row.best && against_best[a] >= alpha) row.indistinguishable_from_best.push_back(a);
    }
    row.best_differs_from_reference = row.best != reference && wilcoxon_holm[row.best] < alpha;
    const std::size_t comparisons = row.algorithms.size() - 1;
    row.can_tell_apart_from_best = analysis::wilcoxon_smallest_p(plan.runs, comparisons) < alpha;
    row.runs_needed_to_tell_apart = analysis::wilcoxon_pairs_needed(comparisons, alpha);
    statistics.distributions.push_back(std::move(row));
  }
  return statistics;
}

StrategyShare strategy_share(const ComparisonPlan& plan, const ComparisonResults& results) {
  StrategyShare share;
  const auto adma_index = reference_index(plan.algorithms);
  if (!std::holds_alternative<sim::AdmaSettings>(plan.algorithms.at(adma_index).strategy)) {
    share.omitted_because = "no ADMA strategy is among the algorithms compared";
    return share;
  }
  for (std::size_t d = 0; d < plan.distributions.size(); ++d) {
    if (!is_basic(plan.distributions[d])) continue;
    std::size_t uniform = 0, decisions = 0, isolated = 0, resources = 0;
    std::vector<double> run_uniform, run_isolated;
    for (const auto* run : results.runs_of(d, adma_index, plan)) {
      const auto& r = run->result;
      const auto run_decisions = static_cast<std::size_t>(r.uniform_strategy_choices + r.clustered_strategy_choices);
      uniform += static_cast<std::size_t>(r.uniform_strategy_choices);
      decisions += run_decisions;
      isolated += static_cast<std::size_t>(r.initially_isolated_resources);
      resources += static_cast<std::size_t>(r.initial_resources);
      if (run_decisions > 0) run_uniform.push_back(double(r.uniform_strategy_choices) / double(run_decisions));
      if (r.initial_resources > 0) run_isolated.push_back(double(r.initially_isolated_resources) / r.initial_resources);
    }
    StrategyShareRow row{plan.distributions[d], analysis::share_of(uniform, decisions),
                         analysis::share_of(isolated, resources), {}, {}};
    if (!run_uniform.empty()) row.per_run_uniform_strategy_share = analysis::summarise(run_uniform);
    if (!run_isolated.empty()) row.per_run_isolated_share = analysis::summarise(run_isolated);
    share.rows.push_back(std::move(row));
  }
  if (share.rows.empty()) share.omitted_because = "none of the basic distributions (uniform, clustered, powerlaw) is in the run";
  return share;
}

}  // namespace forage::evaluators
