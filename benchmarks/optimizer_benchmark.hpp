#pragma once
// The optimiser benchmark (`forage bench --optimizers`): does forage's GA win
// at its own job? Every optimiser gets the same budget (population x
// generations genomes, `trials` trials each, on the same scenario), is run
// from `seeds` seeds per distribution, and the genome it would hand the user
// (GaState::best_genome) is re-scored on `rescore_trials` fresh trial seeds,
// the same seeds for every optimiser and run of a distribution (common random
// numbers), drawn from a stream no optimiser draws from. The shipped
// strategies are re-scored on the same seeds as a yardstick.
//
// Per (distribution, optimiser): mean and SD of the re-scored bests, the mean
// of what the optimisers believed (their own best fitness), and a two-sided
// Mann-Whitney U test of the re-scored bests against the reference optimiser
// (the first entry: forage's default GA). The best-so-far curves (running
// maximum of the generation best against genome-trial evaluations) are
// summarised by median and quartiles over seeds on the grid of generations.
//
// Equal cost: every run may spend the budget's population x generations x
// trials genome-trial evaluations (its simulated hours: evaluations x the
// scenario's duration). An optimiser whose generation costs fewer (the GA
// with adaptive trials; uh-cmaes when the noise lets it) runs more
// generations, stopping before one that would spend more than the budget, and its best is re-scored twice: at
// the budget's generation count (equal genome counts; its last generation
// when it stops before: uh-cmaes raising its trials) and at the end (equal
// simulated hours). For the others the two are the same result.
//
// Each run is a pure function of (entry, distribution, seed, scenario,
// budget): results are bit-identical at any thread count. A benchmark with an
// output directory keeps every finished run there (completed_runs.json), so a
// kill loses at most the run in progress and the same command continues.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/statistics.hpp"
#include "evaluators/output_schema.hpp"
#include "ga/settings.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"

namespace forage::evaluators {

struct OptimizerEntry {
  std::string label;                  // how the table names it ("ga", "ga+sbx", "random", "pagmo:cmaes")
  std::string optimizer;              // what runs it: ga | random | nlopt:NAME | pagmo:NAME
  std::vector<std::string> settings;  // GA settings of this entry, key=value, over the benchmark's
};

// Parses "LABEL=OPTIMIZER" or "LABEL=OPTIMIZER:key=value,key=value" (for
// example "ga-sbx=ga:crossover=sbx,sbx_eta=5" or
// "cmaes-natural=pagmo:cmaes:encoding=natural"), or a bare optimizer name
// ("random", "nlopt:GN_ESCH", "pagmo:cmaes") that is its own label. Throws InputError naming
// `where` for an empty label or an unknown optimizer.
OptimizerEntry parse_optimizer_entry(const std::string& text, const std::string& where);

struct Budget {
  std::string name;  // "small" | "paper"
  int population = 20;
  int generations = 15;
  int trials = 4;
  double duration = 900;  // simulated seconds of the shortened scenario
};
// "small": 20 x 15 x 4 on 900 s (the measurement); "paper": 100 x 30 x 8 on 900 s.
Budget budget_named(const std::string& name);

struct ReferenceStrategy {
  std::string name;  // CPFA_c, ...
  sim::Strategy strategy;
  StrategyRecord record = {};  // its files and their hashes, for the provenance
};

struct OptimizerBenchmarkSettings {
  Budget budget;
  sim::Scenario scenario;  // duration already set from the budget (or overridden)
  ga::GaSettings ga;       // the base GA settings (budget applied); each entry's settings go over them
  std::vector<sim::Distribution> distributions{sim::Distribution::clustered, sim::Distribution::uniform};
  int seeds = 10;          // runs per optimiser and distribution, GA seeds 1..seeds
  int rescore_trials = 40;
  std::vector<OptimizerEntry> entries;  // entries.front() is the reference of the rank tests
  std::vector<ReferenceStrategy> references;
  int threads = 0;
  // For the provenance of the files written: where the scenario came from and
  // the --set overrides (GA and scenario keys), in order.
  std::string scenario_source = "built-in default";
  std::vector<std::pair<std::string, std::string>> overrides;
};

struct OptimizerRun {
  std::string label;
  std::string definition;  // the entry as OPTIMIZER:key=value,... (a finished run is reused only for the same)
  sim::Distribution distribution = sim::Distribution::uniform;
  std::uint64_t seed = 0;
  double believed = 0.0;   // the optimiser's own fitness of its result
  double rescored = 0.0;   // its result's mean over the fresh trials
  std::int64_t evaluations = 0;
  int generations = 0;                 // generations it ran
  double rescored_at_generations = 0;  // re-scored best after the budget's generation count (equal genomes)
  std::vector<double> genome;
  std::vector<double> curve;  // best so far after each generation (NaN after an early stop: carried)
};

struct OptimizerSummary {
  std::string label;
  sim::Distribution distribution = sim::Distribution::uniform;
  double mean = 0.0, sd = 0.0;  // of the re-scored bests
  double believed_mean = 0.0;
  analysis::MannWhitneyResult against_reference;  // U of this entry's re-scored bests vs the reference's
  double at_generations_mean = 0.0, at_generations_sd = 0.0;  // of the re-scored bests at equal genome counts
  analysis::MannWhitneyResult at_generations_against_reference;
  double simulated_hours = 0.0;  // mean per run
  std::vector<double> curve_median, curve_q1, curve_q3;
};

struct ReferenceScore {
  std::string name;
  sim::Distribution distribution = sim::Distribution::uniform;
  double mean = 0.0, sd = 0.0;  // over the re-scoring trials
};

struct OptimizerBenchmarkResult {
  std::vector<double> evaluations;  // the curves' x: genome-trial evaluations after each generation
  std::vector<OptimizerRun> runs;
  std::vector<OptimizerSummary> summaries;  // distribution-major, entries in order
  std::vector<ReferenceScore> references;
};

// The rescoring seeds of a distribution (the same for every optimiser and run).
std::vector<std::uint64_t> benchmark_rescore_seeds(sim::Distribution distribution, int count);

// The genome-trial evaluations one run may spend: the budget's population x
// generations x trials (after --set overrides).
std::int64_t run_evaluation_budget(const OptimizerBenchmarkSettings& settings);

// The trials the benchmark will run, an upper bound: every run's budget and
// re-scoring (twice for the optimisers that can stretch), and the shipped
// strategies' re-scoring; the runs in `completed` are not counted again.
std::int64_t optimizer_benchmark_trials(const OptimizerBenchmarkSettings& settings,
                                        const std::vector<OptimizerRun>& completed = {});
// Refuses (InputError naming the entry) bad entry settings, populations
// pagmo cannot run and adaptive trials outside the GA: before any trial.
void check_optimizer_benchmark(const OptimizerBenchmarkSettings& settings);
// The number of runs: distributions x entries x seeds.
int optimizer_benchmark_runs(const OptimizerBenchmarkSettings& settings);

// The shipped strategies' scores on the re-scoring trials (run first: they
// also time the machine for the wall-time estimate).
std::vector<ReferenceScore> score_references(const OptimizerBenchmarkSettings& settings);

// Runs everything (expensive: see the README for the cost). Runs found in
// `completed` (same label, distribution and seed) are taken as they are and
// not run again. `on_run` is called after each new run, for progress and the
// journal. Throws InputError for a bad entry setting.
OptimizerBenchmarkResult run_optimizer_benchmark(const OptimizerBenchmarkSettings& settings,
                                                 const std::function<void(const OptimizerRun&)>& on_run = {},
                                                 const std::vector<OptimizerRun>& completed = {},
                                                 std::vector<ReferenceScore> references = {});

// The journal of a benchmark directory: the configuration text (every
// setting that decides a run's result, and the forage commit) and the finished
// runs, written atomically after each run.
std::string optimizer_benchmark_config_text(const OptimizerBenchmarkSettings& settings);
void write_completed_runs(const std::string& path, const std::string& config_text,
                          const std::vector<OptimizerRun>& runs);
// Reads DIR/completed_runs.json; throws InputError naming the file when it is
// unreadable or when its configuration differs from `config_text` (naming the
// first line that differs).
std::vector<OptimizerRun> read_completed_runs(const std::string& path, const std::string& config_text);

// The results table as Markdown: one row per optimiser, a column pair per distribution.
std::string optimizer_table_markdown(const OptimizerBenchmarkSettings& settings,
                                     const OptimizerBenchmarkResult& result);

// The provenance of the benchmark's files (docs/outputs.md): `command`,
// forage's version and commit, the scenario, how the seeds were made and the
// shipped strategies' files.
OutputProvenance optimizer_benchmark_provenance(const std::string& command, const OptimizerBenchmarkSettings& settings);

// Each optimiser's summary and the shipped sets' scores, as summary.json and `bench --json` give them.
nlohmann::json optimizer_results_json(const OptimizerBenchmarkResult& result);

// Writes DIR/runs.csv, DIR/summary.json, DIR/report.md and
// DIR/best_so_far_<distribution>.png, each with the provenance above.
void write_optimizer_benchmark(const std::string& directory, const std::string& command,
                               const OptimizerBenchmarkSettings& settings, const OptimizerBenchmarkResult& result);

}  // namespace forage::evaluators
