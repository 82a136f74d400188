#pragma once
// ADMA calibration (`forage calibrate ADMA_FILE --out DIR`): ADMA's two
// response thresholds (theta_1 = pickup_threshold, theta_2 = nest_threshold)
// tuned by the project's GA, as one more ga::Problem.
//
// Objective (docs/outputs.md, "forage calibrate"): for each of the objective
// distributions uniform, clustered and powerlaw, ADMA's mean resources
// delivered divided by the best CPFA specialist's mean on that distribution,
// every algorithm on the same seeds; the fitness is the worst (smallest) of
// the three ratios, to be maximised. Jumble and mystery are not in the
// objective; they are reported as validation.
//
// Seeds. GA trial seed s (drawn by the GA, fresh every generation) stands for
// a block of `runs` runs per objective distribution: run r of distribution D
// uses derive_seed(derive_seed(s, index of D), r) for ADMA and for every
// specialist alike. The fitness of a genome on seed s is the objective on
// that block; with GA trials = T it is the mean over T blocks.
//
// `--objective shares` fits ADMA to the paper's Figure 2 instead: the fitness
// is -share_misfit() of ADMA's CPFA_u shares pooled over the block's runs
// (the specialists are not run in the GA; they are in the re-scoring, so the
// report still gives the ratios), and the genes are those of the file's
// reading (calibration_genome_spec).
//
// When the GA stops, the candidates (the starting thresholds first, the best
// of every generation, the final generation's `finalists` best) are
// re-scored on fresh blocks of `validation_runs` runs per objective
// distribution, from their own stream derive_seed(GA seed, kValidationStream)
// that no generation draws from, and the best re-scored objective is chosen
// (the starting thresholds win ties, so calibration never reports a worse
// file than it was given on those seeds). The chosen and the starting
// thresholds are then run on jumble and mystery too (the validation).
//
// The run directory is resumable like `forage evolve`'s: the GA state is
// ga::save_checkpoint'ed after every generation (and before the first); a
// run started again with the same inputs continues from it, a finished one
// (report.md present) is left as it is.
//
//   DIR/config.yaml        the resolved configuration (provenance first)
//   DIR/checkpoint.bin     the GA state (ga/checkpoint.hpp)
//   DIR/history.csv        one row per generation (genes theta_1, theta_2)
//   DIR/candidates.csv     every re-scored candidate and its ratios
//   DIR/calibration.csv    per distribution, the starting and the calibrated
//                          thresholds: ADMA's mean, the best specialist and
//                          its mean, the ratio with its bootstrap 95% CI,
//                          ADMA's CPFA_u share with its Wilson 95% CI
//   DIR/NAME.yaml          the calibrated ADMA file (provenance in '#' lines;
//                          its CPFA files named relative to it)
//   DIR/report.md          the above on one page, written last
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "analysis/statistics.hpp"
#include "evaluators/output_schema.hpp"
#include "evaluators/trial_runner.hpp"
#include "ga/algorithm.hpp"
#include "ga/problem.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"
#include "sim/strategy_library.hpp"

namespace forage::experiments {

inline constexpr std::uint64_t kValidationStream = 0x43414c49'42524154ULL;  // "CALIBRAT"

// The distributions of the objective, and those reported as validation.
const std::vector<sim::Distribution>& objective_distributions();
const std::vector<sim::Distribution>& validation_distributions();

// What the GA maximises (docs/outputs.md, "forage calibrate").
enum class CalibrationObjective {
  worst_ratio,  // the worst over uniform, clustered, powerlaw of ADMA's mean / the best specialist's
  shares,       // minus the squared distance of ADMA's CPFA_u shares from the paper's, on the logit scale
};
CalibrationObjective parse_calibration_objective(const std::string& text);  // InputError naming --objective
const char* calibration_objective_name(CalibrationObjective objective);    // "worst-ratio", "shares"

// The ADMA paper's Figure 2: the share of decisions choosing CPFA_u on
// uniform, clustered and powerlaw (objective_distributions() order).
inline constexpr double kPaperUniformShares[] = {0.997, 0.0896, 0.2413};
// How near a share counts as reaching the paper's (issue 30: 2 percentage points).
inline constexpr double kShareTolerance = 0.02;
// (logit(share) - logit(paper's share))^2 summed over the three objective
// distributions; the shares are (CPFA_u choices + 1/2) / (decisions + 1), so a
// share of 0 or 1 has a finite logit.
double share_misfit(const std::vector<std::size_t>& uniform_strategy_choices, const std::vector<std::size_t>& decisions);

// theta_1 in [0, 30] (stimulus: resources left near a pickup), theta_2 in
// [0, 50] (stimulus: active pheromone trails), both searched logarithmically
// above 0.1 in the GA's scaled encoding: today's reading's genes.
const ga::GenomeSpec& threshold_genome_spec();
// The genes of an ADMA file's reading (docs/model.md section 6, "Readings"):
// theta_1 and theta_2 (each a probability in [0, 1] under a gate, which adds
// its counts c_1 in [0, 10] and c_2 in [0, 50]), the exponent n in [0.5, 10]
// when the file's hill is not today's n = 2, and the radius r in [0.05, 3] m
// when it sets decision point 1's region.
ga::GenomeSpec calibration_genome_spec(const sim::AdmaSettings& reading);

// The fitted settings of one candidate (those its reading has no gene for
// keep the ADMA file's values).
struct Thresholds {
  double pickup = 1.0;  // theta_1
  double nest = 1.0;    // theta_2
  double exponent = 2.0;
  double radius = 0.0;
  double pickup_count = 0.0;
  double nest_count = 0.0;
  bool operator==(const Thresholds&) const = default;
};

struct CalibrationConfig {
  CalibrationObjective objective = CalibrationObjective::worst_ratio;
  ga::GaSettings ga;       // calibration's own defaults: see default_calibration_ga()
  sim::Scenario scenario;
  int runs = 4;              // runs per objective distribution per GA trial seed
  int validation_runs = 20;  // runs per distribution when re-scoring and validating
  int finalists = 3;         // of the final generation, beside each generation's best
};

// The GA settings calibration starts from: the GA's defaults with population
// 12, 10 generations, 1 trial block, 2 elites (two genes need a small search).
ga::GaSettings default_calibration_ga();
// Takes calibration_runs / validation_runs / calibration_finalists from --set overrides.
void take_calibration_settings(Overrides& overrides, CalibrationConfig& config);
// Trials a calibration of `config` over `specialists` CPFA sets has left after
// `generations_done` generations: the rest of the GA, the re-scoring (an upper
// bound: one candidate a generation, the finalists and the starting
// thresholds, fewer when they repeat) and the validation; without the
// specialists' re-scoring and validation runs when `specialists_rescored` is
// false (CalibrateRequest::shared_specialist_runs holds them).
std::int64_t calibration_trials_left(const CalibrationConfig& config, std::size_t specialists, int generations_done,
                                     bool specialists_rescored = true);
// The specialists' runs of the re-scoring and the validation alone.
std::int64_t specialist_rescoring_trials(const CalibrationConfig& config, std::size_t specialists);
// Whether `directory` (a CalibrateRequest::shared_specialist_runs) holds the
// specialists' re-scoring and validation runs of a calibration of `config`.
bool specialist_rescoring_stored(const CalibrationConfig& config, const std::vector<sim::FoundStrategy>& specialists,
                                 const std::string& directory);

// The ADMA file and specialists of a calibration, found and hashed.
struct CalibrationInputs {
  sim::FoundStrategy adma;                      // algorithm: adma
  std::vector<sim::FoundStrategy> specialists;  // algorithm: cpfa, at least one
};
// The specialists by default: every CPFA strategy file in the ADMA file's
// directory. InputError when `adma` is not an ADMA file or there is none.
CalibrationInputs calibration_inputs(const sim::FoundStrategy& adma, std::vector<sim::FoundStrategy> specialists);

// The GA problem: genome (theta_1, theta_2) -> ADMA with those thresholds ->
// the objective on the seed's block (see the file comment).
class CalibrationProblem : public ga::Problem {
 public:
  CalibrationProblem(const CalibrationConfig& config, const CalibrationInputs& inputs, evaluators::TrialRunner& runner);
  const ga::GenomeSpec& spec() const override { return spec_; }
  void evaluate(const Eigen::MatrixXd& genomes, std::span<const std::uint64_t> trial_seeds,
                Eigen::MatrixXd& trial_scores) override;
  std::string name() const override { return "ADMA calibration"; }
  void set_on_trial_done(std::function<void()> on_trial_done) { on_trial_done_ = std::move(on_trial_done); }
  // Trials one evaluate() of `individuals` genomes on `seeds` seeds runs.
  std::int64_t trials_per_evaluation(std::int64_t individuals, std::int64_t seeds) const;

 private:
  const CalibrationConfig& config_;
  const CalibrationInputs& inputs_;
  evaluators::TrialRunner& runner_;
  ga::GenomeSpec spec_;
  std::function<void()> on_trial_done_;
};

// One set of thresholds measured on one distribution.
struct DistributionScore {
  sim::Distribution distribution;
  std::vector<double> adma;                // delivered per run
  std::string best_specialist;             // highest mean on these runs (first of equals)
  std::vector<double> specialist;          // its delivered per run
  double ratio = 0.0;                      // mean(adma) / mean(specialist); 1 when the specialist delivers nothing
  analysis::Interval ratio_ci95;           // bootstrap over runs, resampled together
  analysis::Share uniform_strategy_share;           // ADMA's CPFA_u decisions among all its decisions (Wilson CI)
};

struct CandidateScore {
  std::string source;  // "starting thresholds", "best of generation 3", "final generation rank 1"
  Thresholds thresholds;
  std::vector<DistributionScore> distributions;  // objective distributions, then (chosen and start only) validation
  double worst_ratio = 0.0;  // min ratio over the objective distributions
  double share_misfit = 0.0;  // share_misfit() of the objective distributions
  double objective = 0.0;     // the config's: worst_ratio, or -share_misfit
};

struct CalibrationResult {
  std::vector<CandidateScore> candidates;  // [0] is the starting thresholds
  std::size_t chosen = 0;
  std::uint64_t validation_seed = 0;  // run r of distribution D: derive_seed(derive_seed(this, D), r)
};

struct CalibrateRequest {
  std::string directory;
  std::string name;  // of the calibrated file; empty: "<ADMA name>_calibrated"
  CalibrationConfig config;
  CalibrationInputs inputs;
  evaluators::OutputProvenance provenance;  // command, scenario record, strategies
  int threads = 0;
  // Also write the calibrated file here, its strategy paths relative to it
  // (forage reproduce's library/, which then holds the whole library).
  std::string library_copy;
  // A directory of specialists' runs shared with other calibrations of the
  // same specialists, scenario and seeds (experiments/shared_specialist_runs.hpp;
  // forage adma-study's DIR/specialists/L/): the re-scoring and the
  // validation take the specialists' runs from it instead of running them,
  // with the same results. Empty: they are run.
  std::string shared_specialist_runs;
};

struct CalibrateOutcome {
  bool interrupted = false;      // SIGINT/SIGTERM: the last generation is saved
  bool already_complete = false; // report.md was there: nothing was run
  int resumed_at = 0;            // generations done when this session started
  ga::GaState state;
  std::optional<CalibrationResult> result;  // when complete
  std::string calibrated_file;              // DIR/NAME.yaml
};

// Validates the directory before anything is written: an empty or new one
// starts a run, one holding a calibration of the same inputs continues it (or
// is left alone when complete), anything else is an InputError (exit 2)
// naming what differs.
void check_calibration_directory(const CalibrateRequest& request);
// Runs (or continues) the calibration to its end or to a signal.
CalibrateOutcome run_calibration(const CalibrateRequest& request);

// The config text a calibration's checkpoint carries (GA settings, then
// context): runs, validation runs, finalists, the ADMA file and specialists
// with their content hashes, the scenario.
std::string calibration_config_text(const CalibrationConfig& config, const CalibrationInputs& inputs);

}  // namespace forage::experiments
