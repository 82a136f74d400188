#pragma once
// The comparison protocol (docs/model.md section 8): every algorithm run on every
// distribution, run by run on the same placements, then summarised and
// tested against ADMA.
//
// Seeds: distribution D gets its own base seed
// distribution_seed(seed, D) = derive_seed(seed, index of D in
// uniform, clustered, powerlaw, jumble, mystery), and run r of D uses
// derive_seed(that, r) for every algorithm. Placements depend only on
// (scenario, distribution, seed), so within a distribution all algorithms see
// the same resources in run r (the published statistics below are unpaired
// Welch tests all the same). Distributions get independent placements (jumble
// and mystery start alike in a run otherwise), a distribution's rows do not
// depend on which other distributions are compared, and
// `forage evaluate NAME -d D --seed <distribution_seed> --trials N`
// reproduces the comparison's rows for NAME on D exactly.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "analysis/statistics.hpp"
#include "evaluators/trial_runner.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"
#include "sim/trial.hpp"

namespace forage::evaluators {

// The algorithms of the published comparison, in table order: strategy
// names looked up in the strategy library (sim/strategy_library.hpp).
inline constexpr const char* kDefaultComparisonAlgorithms = "ADMA,CPFA_u,CPFA_c,CPFA_p,CPFA_j,CPFA_m,DDSA";
// The reference every other algorithm is tested against: the algorithm
// labelled ADMA, else the first ADMA strategy, else the first algorithm.
inline constexpr const char* kComparisonReference = "ADMA";

// Parses a comma-separated list of names against `known` (case-insensitive,
// canonical spelling returned, in the order given). An empty item, an unknown
// name (with a "did you mean") or a name listed twice is an InputError naming
// `option`.
std::vector<std::string> parse_name_list(const std::string& list, const std::vector<std::string>& known,
                                         const std::string& option);

struct ComparisonAlgorithm {
  std::string name;  // as in the tables: the strategy file's `name:`
  std::string strategy_file;  // where it was read from, for the record
  sim::Strategy strategy;
  std::vector<std::string> files;   // every file read (an ADMA file, then its two CPFA files)
  std::vector<std::string> hashes;  // their content hashes
};

// The index of the reference algorithm of a plan (see kComparisonReference).
std::size_t reference_index(const std::vector<ComparisonAlgorithm>& algorithms);

// The base seed of `distribution`'s runs (see the top of this file).
std::uint64_t distribution_seed(std::uint64_t seed, sim::Distribution distribution);

struct ComparisonPlan {
  std::vector<sim::Distribution> distributions;
  std::vector<ComparisonAlgorithm> algorithms;
  int runs = 100;  // per (distribution, algorithm); at least 2 for the statistics
  std::uint64_t seed = 1;
};

// One simulated run of the comparison.
struct ComparisonRun {
  sim::Distribution distribution;
  std::size_t algorithm;  // index into ComparisonPlan::algorithms
  int run;
  std::uint64_t seed;
  sim::RunResult result;
};

struct ComparisonResults {
  std::vector<ComparisonRun> runs;  // distribution-major, then algorithm (plan order), then run
  // The runs of (distribution index in the plan, algorithm index).
  std::vector<const ComparisonRun*> runs_of(std::size_t distribution, std::size_t algorithm,
                                            const ComparisonPlan& plan) const;
};

// Every (distribution, algorithm, run) of the plan in result order, with its
// seed and an empty result. Throws std::invalid_argument for an empty plan or
// fewer than 2 runs.
ComparisonResults comparison_trials(const ComparisonPlan& plan);

// The trials of a plan finished so far: done[i] != 0 when results[i] holds
// trial i (index into comparison_trials(plan).runs).
struct FinishedTrials {
  std::vector<sim::RunResult> results;
  std::vector<char> done;
  std::size_t count() const;
};

// Every trial not yet in `finished` on `runner`, in a few large slices so the
// back-end can spread them over its workers; `on_trial_done` is called once
// per finished trial, from any thread. After each slice, and when a signal
// abandons one (forage::Interrupted is then rethrown), `finished` holds every
// trial done so far and `save` is called with it. Results are bit-identical
// at any thread count and however the work was interrupted and resumed.
ComparisonResults run_comparison(const sim::Scenario& scenario, const ComparisonPlan& plan, TrialRunner& runner,
                                 const std::function<void()>& on_trial_done = {}, FinishedTrials* finished = nullptr,
                                 const std::function<void(const FinishedTrials&)>& save = {});

// Resources delivered by one algorithm on one distribution and its tests
// against the reference (none for the reference itself). Runs of a
// distribution share seeds, so the paired tests (paired t, Wilcoxon
// signed-rank) are the ones that use the design; Welch's unpaired t-test is
// kept because it is the published protocol. The paired tests' p values are
// Holm-adjusted across the comparisons of the distribution (one family per
// test: the algorithms other than the reference).
struct AlgorithmStatistics {
  std::string algorithm;
  analysis::Summary delivered;
  analysis::Interval bootstrap_ci95;  // percentile bootstrap of the mean (never outside [min, max])
  std::optional<analysis::WelchResult> against_reference;  // unadjusted
  std::optional<analysis::PairedTResult> paired_t;
  std::optional<analysis::WilcoxonResult> wilcoxon;
  double paired_t_holm = 0.0;  // Holm-adjusted p of paired_t
  double wilcoxon_holm = 0.0;  // Holm-adjusted p of wilcoxon
  std::optional<analysis::Difference> difference;  // mean(this) - mean(reference), paired bootstrap 95% CI
  // Against the best algorithm of the distribution: Wilcoxon signed-rank,
  // Holm-adjusted across the others (NaN for the best itself).
  double wilcoxon_against_best_holm = 0.0;
};

struct DistributionStatistics {
  sim::Distribution distribution;
  std::vector<AlgorithmStatistics> algorithms;  // plan order
  std::size_t best = 0;  // highest mean delivered (the first of equals)
  // The best differs from the reference at alpha by the Holm-adjusted
  // Wilcoxon signed-rank test (false when the best is the reference).
  bool best_differs_from_reference = false;
  // Algorithms whose Holm-adjusted Wilcoxon p against the best is at least
  // alpha: statistically indistinguishable from it (the best not included).
  std::vector<std::size_t> indistinguishable_from_best;
  // Whether the runs are enough for that test to tell any algorithm apart
  // from the best at all (the smallest Holm-adjusted p it can give is below
  // alpha), and the runs it would need; when not, "indistinguishable" only
  // says the runs are too few.
  bool can_tell_apart_from_best = true;
  std::size_t runs_needed_to_tell_apart = 0;
};

struct ComparisonStatistics {
  // ADMA when it is in the plan, otherwise the first algorithm (a modelling
  // choice recorded in summary.json and the report).
  std::string reference;
  std::size_t reference_index = 0;
  double alpha = 0.05;
  int bootstrap_replicates = 10000;
  std::vector<DistributionStatistics> distributions;  // plan order
};

ComparisonStatistics compare_statistics(const ComparisonPlan& plan, const ComparisonResults& results,
                                        double alpha = 0.05);

// docs/model.md section 8: for ADMA, the share of CPFA_u among all its recorded
// decisions (both decision points, pooled over the runs) beside the share of
// initially isolated resources (no other resource within the survey radius at
// the start, pooled over the same runs' placements). Both Wilson intervals
// treat the pooled counts as independent draws, so they understate the
// between-run spread; `per_run_*` give that spread.
struct StrategyShareRow {
  sim::Distribution distribution;
  analysis::Share uniform_strategy_share;
  analysis::Share isolated_resources;
  analysis::Summary per_run_uniform_strategy_share;   // one value per run with any decision
  analysis::Summary per_run_isolated_share;  // one value per run
};

struct StrategyShare {
  std::vector<StrategyShareRow> rows;  // basic distributions (uniform, clustered, powerlaw) in the plan, plan order
  std::string omitted_because;  // empty when rows are given
};

StrategyShare strategy_share(const ComparisonPlan& plan, const ComparisonResults& results);

}  // namespace forage::evaluators
