#pragma once
// A run directory of `forage evolve` / `forage resume`: what is in it, how a
// run starts, continues and stops, and what it writes after every generation.
//
//   DIR/config.yaml     the resolved configuration (distribution, optimizer, GA
//                       settings, scenario), for people; `forage resume` compares
//                       it with the checkpoint and refuses a changed key unless
//                       --force
//   DIR/checkpoint.bin  the whole GA state, written atomically after every
//                       generation (and once before the first), so a kill at
//                       any moment loses at most the generation in progress
//   DIR/history.csv     one row per generation (ga/history.hpp)
//   DIR/best.yaml       during the run: the best genome so far by its
//                       generation's (noisy) score; once the run stops: the
//                       candidate with the best re-scored fitness on fresh
//                       seeds (see Rescoring). A CPFA strategy file with
//                       provenance, usable by `forage evaluate` directly
//   DIR/rescored.csv    once the run stops: every re-scored candidate
//   DIR/fitness.png     best and mean fitness per generation
//
// Every check (directory state, checkpoint readable, configuration unchanged)
// happens in prepare_*(), before anything is written; execute() does the work.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "analysis/statistics.hpp"
#include "evaluators/output_schema.hpp"
#include "evaluators/trial_runner.hpp"
#include "ga/algorithm.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"

namespace forage::evaluators {

// Everything that defines an evolution experiment. Its text form (run_config_text)
// is flat "key: value" lines: the GA settings, then distribution, optimizer and
// every scenario setting. GA and scenario keys never collide, which is also what
// lets one --set reach both readers.
struct RunConfig {
  ga::GaSettings ga;
  sim::Scenario scenario;
  sim::Distribution distribution = sim::Distribution::uniform;
  std::string optimizer = "ga";  // "ga", "random" (search), "nlopt:NAME" or "pagmo:NAME" (see optimizer_names())
  // Re-scoring when the run stops: trials per candidate on fresh seeds (40
  // gives a 95% CI of about +-3% of the mean at a 10% coefficient of
  // variation), and how many of the final generation's best are candidates
  // beside the best of every generation.
  int rescore_trials = 40;
  int rescore_finalists = 5;
};

// Trials a GA run of `config` has left after `generations_done` generations:
// the rest of its generations and the re-scoring when it stops. The re-scoring
// is an upper bound (one candidate a generation and the finalists; fewer when
// a genome repeats), known exactly only at the end.
std::int64_t evolution_trials_left(const RunConfig& config, int generations_done);

// Takes rescore_trials / rescore_finalists from --set overrides (range-checked).
void take_rescore_settings(Overrides& overrides, RunConfig& config);

// The optimizer spellings accepted by --optimizer.
const std::vector<std::string>& optimizer_names();
// Throws InputError (naming `where`) for an unknown optimizer.
void check_optimizer(const std::string& optimizer, const std::string& where);
// check_optimizer(), then, for pagmo:NAME, that pagmo can run a population of
// `population` CPFA genomes (its own limits: CMA-ES needs 5, SADE 7, ...).
void check_optimizer_population(const std::string& optimizer, int population, const std::string& where);

// (genome, trial) evaluations one generation of `optimizer` costs: the GA's
// race with adaptive trials, population x trials otherwise.
std::int64_t optimizer_evaluations_per_generation(const std::string& optimizer, const ga::GaSettings& settings);

// Runs `optimizer` ("ga", "random", "nlopt:NAME" or "pagmo:NAME") on `problem` from `state`
// (a fresh or loaded one) until its stop criterion; `state` leaves holding the
// result. `after_generation` as ga::GeneticAlgorithm::run. Adaptive trials
// with another optimiser than the GA are refused (InputError).
ga::StopReason run_optimizer(const std::string& optimizer, ga::Problem& problem, ga::GaState& state,
                             const std::function<bool(const ga::GaState&)>& after_generation = {});

// The GaState context: distribution, optimizer, then the scenario.
std::string run_context(const RunConfig& config);
// == ga::config_text() of a state started with run_context(config).
std::string run_config_text(const RunConfig& config);
// Parses a config text (config.yaml or a checkpoint's config) back; keys it
// lacks take their defaults. Bad values are InputErrors naming `source`.
RunConfig parse_run_config(const std::string& text, const std::string& source);
// Every key of a config text (for unknown-key messages).
std::vector<std::string> run_config_keys();
// The provenance of a run's files (evaluators/output_schema.hpp).
OutputProvenance evolution_provenance(const RunConfig& config);
// config.yaml: a comment header (provenance) then run_config_text().
std::string run_config_yaml(const RunConfig& config);
// "default scenario" or "default scenario with robots=6, duration=120" (for provenance).
std::string describe_scenario(const sim::Scenario& scenario);

struct RunPaths {
  explicit RunPaths(const std::string& directory);
  std::string directory, config, checkpoint, history, best, fitness_png, rescored;
};

// Re-scoring the candidates of a stopped evolution on fresh seeds.
//
// A GA's best score is optimistic: it is the maximum of many noisy means on a
// few shared seeds. The candidates (the best genome of every generation and
// the final generation's `rescore_finalists` best, duplicates dropped) are
// each run on the same `rescore_trials` seeds, drawn from their own stream
// derive_seed(derive_seed(GA seed, kRescoreStream), t) that no generation
// draws from (generations draw from the GA's xoshiro stream), and the one
// with the highest re-scored mean becomes best.yaml.
inline constexpr std::uint64_t kRescoreStream = 0x52455343'4f524553ULL;  // "RESCORES"
std::vector<std::uint64_t> rescore_seeds(const RunConfig& config);
// Each candidate's 95% CI is the bootstrap percentile interval of its mean,
// resampled with derive_seed(GA seed, kRescoreBootstrapStream), as evaluate's
// is with its --seed.
inline constexpr std::uint64_t kRescoreBootstrapStream = 0x424f4f54ULL;  // "BOOT"

struct RescoredCandidate {
  std::string source;              // "best of generation 7" / "final generation rank 2"
  int generation = 0;              // 1-based generation it comes from
  Eigen::VectorXd genome;
  double evolution_fitness = 0.0;  // its score during the evolution
  analysis::Summary rescored;      // resources delivered on the fresh seeds
};

struct Rescoring {
  int generation = 0;  // generations completed when it was made
  std::uint64_t seed = 0;  // derive_seed(GA seed, kRescoreStream): trial t uses derive_seed(seed, t)
  int trials = 0;
  std::vector<RescoredCandidate> candidates;
  std::size_t chosen = 0;  // highest re-scored mean (the first of equals)
};

Rescoring rescore_candidates(const RunConfig& config, const ga::GaState& state, TrialRunner& runner,
                             const std::function<void()>& on_trial_done = {});
// rescored.csv: one row per candidate.
std::string rescoring_csv(const Rescoring& rescoring, const std::vector<std::string>& gene_names);
// The re-scoring a stopped run recorded in rescored.csv (`csv`), when it is
// `state`'s: the same candidates in order (source, generation, score during
// evolution, genome to the bit), trials, seed and choice. Each candidate's
// count, mean, sd and 95% CI are read back (every digit is written); its other
// summary figures are NaN. nullopt for anything else, a rows hash (core/csv.hpp)
// that is missing or does not match included (re-score instead).
std::optional<Rescoring> recorded_rescoring(const RunConfig& config, const ga::GaState& state, const std::string& csv);
// "re-scored 312.4 [305.1, 319.7] (95% CI) over 40 fresh trials"
std::string describe_rescored(const analysis::Summary& rescored);

struct EvolveRequest {
  std::string directory;
  RunConfig config;
  int threads = 0;
  bool resume = false;  // continue the run in `directory` if it has one
  bool force = false;   // with resume: accept a changed config; without: start over
};

struct ResumeRequest {
  std::string directory;
  std::optional<int> generations;  // new generation count (extends the run)
  int threads = 0;
  bool force = false;  // accept a config.yaml that differs from the checkpoint
};

struct RunOutcome {
  RunPaths paths{""};
  ga::StopReason stop_reason = ga::StopReason::none;
  bool interrupted = false;   // SIGINT/SIGTERM: the last completed generation is saved
  int generations_run = 0;    // in this session
  ga::GaState state;          // the final state
  std::optional<Rescoring> rescoring;  // when the run stopped (not when interrupted)
  std::vector<std::string> notes;  // things the user should know (forced config changes, ...)
};

class EvolutionRun {
 public:
  // Validate everything, write nothing. InputError for bad input: a non-empty
  // directory without --resume/--force, an unreadable checkpoint, a changed
  // configuration (naming the keys) without --force, a resume of an NLopt run.
  static EvolutionRun prepare_evolve(const EvolveRequest& request);
  static EvolutionRun prepare_resume(const ResumeRequest& request);

  // Runs to the stop criterion or until SIGINT/SIGTERM (core/interruption.hpp:
  // the first abandons the generation in progress within about a second and
  // returns with the last completed generation saved; a second exits 130 at
  // once, that checkpoint already on disk).
  RunOutcome execute();

  const RunConfig& config() const { return config_; }
  const ga::GaState& state() const { return state_; }
  bool fresh() const { return fresh_; }

 private:
  EvolutionRun(RunPaths paths, RunConfig config, ga::GaState state, int threads, bool fresh, bool start_over);
  void write_outputs(const ga::GaState& state, const Rescoring* rescoring = nullptr) const;

  RunPaths paths_;
  RunConfig config_;
  ga::GaState state_;
  int threads_ = 0;
  bool fresh_ = true;       // a new run (generation 0)
  bool start_over_ = false; // --force on a directory holding an old run
  std::vector<std::string> notes_;
};

// The best genome of a state as a strategy file's text, with provenance:
// the re-scored choice when `rescoring` is given, else the best so far.
std::string best_strategy_yaml(const std::string& name, const RunConfig& config, const ga::GaState& state,
                               const std::string& source, const Rescoring* rescoring = nullptr);

// `forage export DIR --name NAME --to FILE`: the run's best genome into a
// strategy file. Refuses (InputError) a missing/corrupt checkpoint, a run with
// no completed generation, and an existing FILE unless `force`.
// The genome exported is the re-scored choice: the run's own re-scoring when
// it stopped at its last generation, otherwise the candidates are re-scored
// now (on `threads` workers).
struct ExportResult {
  std::string path;
  sim::CpfaParameters parameters;
  double fitness = 0.0;  // during evolution
  int generation = 0;    // 1-based
  std::string rescored;  // describe_rescored()
};
ExportResult export_best(const std::string& directory, const std::string& name, const std::string& to, bool force,
                         int threads = 0);
// The distribution a run directory's evolution was for (InputError when it
// holds no readable checkpoint).
std::string exported_distribution(const std::string& directory);


}  // namespace forage::evaluators
