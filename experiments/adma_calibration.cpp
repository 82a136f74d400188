#include "experiments/adma_calibration.hpp"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/input_error.hpp"
#include "core/interruption.hpp"
#include "core/progress_bar.hpp"
#include "core/random.hpp"
#include "core/run_directory.hpp"
#include "core/run_lock.hpp"
#include "evaluators/backend.hpp"
#include "experiments/shared_specialist_runs.hpp"
#include "optimisers/evolution_run.hpp"
#include "ga/checkpoint.hpp"
#include "ga/history.hpp"

namespace forage::experiments {

namespace fs = std::filesystem;

namespace {

constexpr int kBootstrapReplicates = 2000;

std::uint64_t distribution_index(sim::Distribution distribution) { return static_cast<std::uint64_t>(distribution); }

// Run r of distribution D in the block of `seed`.
std::uint64_t block_seed(std::uint64_t seed, sim::Distribution distribution, int run) {
  return derive_seed(derive_seed(seed, distribution_index(distribution)), static_cast<std::uint64_t>(run));
}

sim::Strategy adma_with(const CalibrationInputs& inputs, const Thresholds& thresholds) {
  sim::AdmaSettings settings = std::get<sim::AdmaSettings>(inputs.adma.file.strategy);
  settings.pickup_threshold = thresholds.pickup;
  settings.nest_threshold = thresholds.nest;
  settings.response_exponent = thresholds.exponent;
  settings.pickup_radius = thresholds.radius;
  settings.pickup_count = thresholds.pickup_count;
  settings.nest_count = thresholds.nest_count;
  return settings;
}

const sim::AdmaSettings& reading_of(const CalibrationInputs& inputs) {
  return std::get<sim::AdmaSettings>(inputs.adma.file.strategy);
}

Thresholds starting_thresholds(const CalibrationInputs& inputs) {
  const auto& settings = reading_of(inputs);
  return {settings.pickup_threshold, settings.nest_threshold, settings.response_exponent,
          settings.pickup_radius,    settings.pickup_count,   settings.nest_count};
}

// The gene named as calibration_genome_spec names it, in `thresholds`.
double& gene_in(Thresholds& thresholds, const std::string& name) {
  if (name == "theta_1") return thresholds.pickup;
  if (name == "theta_2") return thresholds.nest;
  if (name == "n") return thresholds.exponent;
  if (name == "r") return thresholds.radius;
  if (name == "c_1") return thresholds.pickup_count;
  return thresholds.nest_count;  // c_2
}

Thresholds thresholds_of(const CalibrationInputs& inputs, const Eigen::Ref<const Eigen::VectorXd>& genome) {
  Thresholds thresholds = starting_thresholds(inputs);
  const auto names = calibration_genome_spec(reading_of(inputs)).names();
  for (std::size_t g = 0; g < names.size(); ++g) gene_in(thresholds, names[g]) = genome(static_cast<Eigen::Index>(g));
  return thresholds;
}

// The CPFA_u choices and all decisions of each distribution's runs.
void count_choices(const std::vector<std::vector<sim::RunResult>>& by_distribution, std::vector<std::size_t>& uniform,
                   std::vector<std::size_t>& decisions) {
  uniform.assign(by_distribution.size(), 0);
  decisions.assign(by_distribution.size(), 0);
  for (std::size_t d = 0; d < by_distribution.size(); ++d)
    for (const auto& run : by_distribution[d]) {
      uniform[d] += static_cast<std::size_t>(run.uniform_strategy_choices);
      decisions[d] += static_cast<std::size_t>(run.uniform_strategy_choices + run.clustered_strategy_choices);
    }
}

double ratio_of(double adma_mean, double specialist_mean) {
  // Nothing to beat: a specialist that delivers nothing is matched by anything.
  return specialist_mean > 0.0 ? adma_mean / specialist_mean : 1.0;
}

double mean_of(const std::vector<double>& values) {
  double sum = 0.0;
  for (const double value : values) sum += value;  // in order: no dependence on vectorisation
  return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
}

// Every candidate and every specialist on `runs` runs of each distribution of
// the block `seed`, in one batch: results[c][d][r] for candidate c (then the
// specialists, after the candidates).
std::vector<std::vector<std::vector<sim::RunResult>>> run_block(
    const CalibrationConfig& config, const CalibrationInputs& inputs, evaluators::TrialRunner& runner,
    const std::vector<Thresholds>& candidates, const std::vector<sim::Distribution>& distributions,
    std::uint64_t seed, int runs, const std::function<void()>& on_trial_done) {
  std::vector<sim::Strategy> strategies;
  strategies.reserve(candidates.size() + inputs.specialists.size());
  for (const auto& thresholds : candidates) strategies.push_back(adma_with(inputs, thresholds));
  for (const auto& specialist : inputs.specialists) strategies.push_back(specialist.file.strategy);
  std::vector<evaluators::TrialTask> tasks;
  for (const auto& strategy : strategies)
    for (const auto distribution : distributions)
      for (int r = 0; r < runs; ++r) tasks.push_back({&strategy, distribution, block_seed(seed, distribution, r)});
  const auto results = runner.run(config.scenario, tasks, on_trial_done);
  std::vector<std::vector<std::vector<sim::RunResult>>> shaped(strategies.size());
  std::size_t next = 0;
  for (auto& by_distribution : shaped) {
    by_distribution.resize(distributions.size());
    for (auto& by_run : by_distribution)
      for (int r = 0; r < runs; ++r) by_run.push_back(results[next++]);
  }
  return shaped;
}

std::vector<double> delivered(const std::vector<sim::RunResult>& runs) {
  std::vector<double> values;
  for (const auto& run : runs) values.push_back(static_cast<double>(run.resources_delivered));
  return values;
}

// The specialist with the highest mean on distribution d (first of equals).
std::size_t best_specialist(const std::vector<std::vector<std::vector<sim::RunResult>>>& results,
                            std::size_t specialists_from, std::size_t d) {
  std::size_t best = specialists_from;
  for (std::size_t k = specialists_from; k < results.size(); ++k)
    if (mean_of(delivered(results[k][d])) > mean_of(delivered(results[best][d]))) best = k;
  return best;
}

std::string specialist_names(const CalibrationInputs& inputs) {
  std::string names;
  for (const auto& specialist : inputs.specialists) names += (names.empty() ? "" : ",") + specialist.file.name;
  return names;
}

}  // namespace

const std::vector<sim::Distribution>& objective_distributions() {
  static const std::vector<sim::Distribution> distributions{sim::Distribution::uniform, sim::Distribution::clustered,
                                                            sim::Distribution::powerlaw};
  return distributions;
}

const std::vector<sim::Distribution>& validation_distributions() {
  static const std::vector<sim::Distribution> distributions{sim::Distribution::jumble, sim::Distribution::mystery};
  return distributions;
}

CalibrationObjective parse_calibration_objective(const std::string& text) {
  if (text == "worst-ratio") return CalibrationObjective::worst_ratio;
  if (text == "shares") return CalibrationObjective::shares;
  throw InputError(fmt::format("--objective {}: expected worst-ratio or shares", text));
}

const char* calibration_objective_name(CalibrationObjective objective) {
  return objective == CalibrationObjective::shares ? "shares" : "worst-ratio";
}

double share_misfit(const std::vector<std::size_t>& uniform_strategy_choices, const std::vector<std::size_t>& decisions) {
  const auto logit = [](double p) { return std::log(p / (1.0 - p)); };
  double misfit = 0.0;
  for (std::size_t d = 0; d < std::size(kPaperUniformShares); ++d) {
    const double share = (static_cast<double>(uniform_strategy_choices[d]) + 0.5) / (static_cast<double>(decisions[d]) + 1.0);
    const double residual = logit(share) - logit(kPaperUniformShares[d]);
    misfit += residual * residual;
  }
  return misfit;
}

ga::GenomeSpec calibration_genome_spec(const sim::AdmaSettings& reading) {
  if (reading.response == sim::AdmaResponse::hill && reading.response_exponent == 2.0 && reading.pickup_radius == 0.0)
    return threshold_genome_spec();
  std::vector<ga::GeneSpec> genes;
  const bool gate = reading.response == sim::AdmaResponse::gate;
  genes.push_back({"theta_1", 0.0, gate ? 1.0 : 30.0});
  genes.push_back({"theta_2", 0.0, gate ? 1.0 : 50.0});
  if (!gate) genes[0].knee = genes[1].knee = 0.1;
  if (gate) {
    genes.push_back({"c_1", 0.0, 10.0});
    genes.push_back({"c_2", 0.0, 50.0});
  } else if (reading.response_exponent != 2.0) {
    genes.push_back({"n", 0.5, 10.0});
  }
  if (reading.pickup_radius > 0.0) genes.push_back({"r", 0.05, 3.0});
  return ga::GenomeSpec(std::move(genes));
}

const ga::GenomeSpec& threshold_genome_spec() {
  static const ga::GenomeSpec spec = [] {
    ga::GeneSpec pickup{"theta_1", 0.0, 30.0};
    ga::GeneSpec nest{"theta_2", 0.0, 50.0};
    pickup.knee = 0.1;
    nest.knee = 0.1;
    return ga::GenomeSpec({pickup, nest});
  }();
  return spec;
}

ga::GaSettings default_calibration_ga() {
  ga::GaSettings settings;
  settings.population = 12;
  settings.generations = 10;
  settings.trials = 1;
  settings.elites = 2;
  return settings;
}

void take_calibration_settings(Overrides& overrides, CalibrationConfig& config) {
  overrides.take_whole_number("calibration_runs", 1, 100000, config.runs);
  overrides.take_whole_number("validation_runs", 2, 100000, config.validation_runs);
  overrides.take_whole_number("calibration_finalists", 0, 100000, config.finalists);
}

CalibrationInputs calibration_inputs(const sim::FoundStrategy& adma, std::vector<sim::FoundStrategy> specialists) {
  if (!std::holds_alternative<sim::AdmaSettings>(adma.file.strategy))
    throw InputError(fmt::format("{}: algorithm {} is not adma; forage calibrate tunes an ADMA file's thresholds",
                                 adma.path, sim::algorithm_name(adma.file.strategy)));
  if (specialists.empty()) {
    const std::string directory = fs::path(adma.path).parent_path().empty() ? "." : fs::path(adma.path).parent_path().string();
    for (auto& found : sim::find_strategies(directory, directory, "--specialists"))
      if (std::holds_alternative<sim::CpfaParameters>(found.file.strategy)) specialists.push_back(std::move(found));
    if (specialists.empty())
      throw InputError(fmt::format("{}: no CPFA strategy file beside it to compare ADMA with; name the specialists "
                                   "with --specialists",
                                   adma.path));
  }
  for (const auto& specialist : specialists)
    if (!std::holds_alternative<sim::CpfaParameters>(specialist.file.strategy))
      throw InputError(fmt::format("--specialists: {} is {}, not a CPFA strategy", specialist.path,
                                   sim::algorithm_name(specialist.file.strategy)));
  return {adma, std::move(specialists)};
}

// ---------------------------------------------------------------------------
// The problem

CalibrationProblem::CalibrationProblem(const CalibrationConfig& config, const CalibrationInputs& inputs,
                                       evaluators::TrialRunner& runner)
    : config_(config), inputs_(inputs), runner_(runner), spec_(calibration_genome_spec(reading_of(inputs))) {}

namespace {
// Every candidate and specialist, `runs` runs on each of `distributions`.
std::int64_t block_trials(std::int64_t candidates, std::size_t specialists, std::size_t distributions, int runs) {
  return (candidates + static_cast<std::int64_t>(specialists)) * static_cast<std::int64_t>(distributions) * runs;
}
}  // namespace

// The specialists a GA generation runs beside the candidates: none when fitting shares.
std::size_t specialists_in_ga(const CalibrationConfig& config, std::size_t specialists) {
  return config.objective == CalibrationObjective::shares ? 0 : specialists;
}

std::int64_t CalibrationProblem::trials_per_evaluation(std::int64_t individuals, std::int64_t seeds) const {
  return seeds * block_trials(individuals, specialists_in_ga(config_, inputs_.specialists.size()),
                              objective_distributions().size(), config_.runs);
}

std::int64_t calibration_trials_left(const CalibrationConfig& config, std::size_t specialists, int generations_done,
                                     bool specialists_rescored) {
  const std::int64_t generations_left = std::max(0, config.ga.generations - generations_done);
  const std::int64_t genetic = generations_left * config.ga.trials *
                               block_trials(config.ga.population, specialists_in_ga(config, specialists),
                                            objective_distributions().size(), config.runs);
  const std::size_t rescored = specialists_rescored ? specialists : 0;
  const std::int64_t rescoring = block_trials(1 + config.ga.generations + config.finalists, rescored,
                                              objective_distributions().size(), config.validation_runs);
  const std::int64_t validation = block_trials(2, rescored, validation_distributions().size(), config.validation_runs);
  return genetic + rescoring + validation;
}

std::int64_t specialist_rescoring_trials(const CalibrationConfig& config, std::size_t specialists) {
  return calibration_trials_left(config, specialists, config.ga.generations, true) -
         calibration_trials_left(config, specialists, config.ga.generations, false);
}

void CalibrationProblem::evaluate(const Eigen::MatrixXd& genomes, std::span<const std::uint64_t> trial_seeds,
                                  Eigen::MatrixXd& trial_scores) {
  std::vector<Thresholds> candidates;
  for (Eigen::Index i = 0; i < genomes.rows(); ++i)
    candidates.push_back(thresholds_of(inputs_, genomes.row(i).transpose()));
  const auto& distributions = objective_distributions();
  const bool shares = config_.objective == CalibrationObjective::shares;
  CalibrationInputs without_specialists{inputs_.adma, {}};
  for (std::size_t t = 0; t < trial_seeds.size(); ++t) {
    const auto results = run_block(config_, shares ? without_specialists : inputs_, runner_, candidates, distributions,
                                   trial_seeds[t], config_.runs, on_trial_done_);
    for (std::size_t c = 0; c < candidates.size() && shares; ++c) {
      std::vector<std::size_t> uniform, decisions;
      count_choices(results[c], uniform, decisions);
      trial_scores(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(t)) = -share_misfit(uniform, decisions);
    }
    for (std::size_t c = 0; c < candidates.size() && !shares; ++c) {
      double worst = 0.0;
      for (std::size_t d = 0; d < distributions.size(); ++d) {
        const std::size_t best = best_specialist(results, candidates.size(), d);
        const double ratio = ratio_of(mean_of(delivered(results[c][d])), mean_of(delivered(results[best][d])));
        worst = d == 0 ? ratio : std::min(worst, ratio);
      }
      trial_scores(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(t)) = worst;
    }
  }
}

// ---------------------------------------------------------------------------
// Re-scoring and validation

namespace {

// The specialists' runs on `distributions` in the re-scoring block of `seed`.
SpecialistBlock rescoring_block(const CalibrationConfig& config, const std::vector<sim::FoundStrategy>& specialists,
                                const std::vector<sim::Distribution>& distributions, std::uint64_t seed) {
  return {&config.scenario, &specialists, distributions, seed, config.validation_runs};
}

// The candidates and the specialists on `validation_runs` runs of each of
// `distributions` in the block of `seed`, under a progress bar. With `shared`,
// the specialists' runs come from it when it holds the block, and go into it
// when it does not.
void score_on(const CalibrationConfig& config, const CalibrationInputs& inputs, evaluators::TrialRunner& runner,
              const std::vector<Thresholds>& candidates, const std::vector<sim::Distribution>& distributions,
              std::uint64_t seed, const SharedSpecialistRuns* shared, const std::string& label,
              std::vector<std::vector<DistributionScore>>& scores) {
  const SpecialistBlock block = rescoring_block(config, inputs.specialists, distributions, seed);
  const std::optional<SpecialistDelivered> known = shared ? shared->find(block) : std::nullopt;
  const CalibrationInputs only_adma{inputs.adma, {}};
  const std::size_t run_strategies = candidates.size() + (known ? 0 : inputs.specialists.size());
  ProgressBar progress(label, static_cast<std::int64_t>(run_strategies * distributions.size()) * config.validation_runs);
  auto results = run_block(config, known ? only_adma : inputs, runner, candidates, distributions, seed,
                           config.validation_runs, [&] { progress.advance(); });
  progress.finish();
  if (known) {
    for (const auto& specialist : *known) {
      auto& by_distribution = results.emplace_back();
      for (const auto& runs : specialist) {
        auto& by_run = by_distribution.emplace_back();
        for (const int delivered : runs) by_run.push_back(sim::RunResult{.resources_delivered = delivered});
      }
    }
  } else if (shared) {
    SpecialistDelivered delivered(inputs.specialists.size());
    for (std::size_t k = 0; k < inputs.specialists.size(); ++k)
      for (const auto& runs : results[candidates.size() + k]) {
        auto& by_run = delivered[k].emplace_back();
        for (const auto& run : runs) by_run.push_back(run.resources_delivered);
      }
    shared->store(block, delivered);
  }
  scores.assign(candidates.size(), {});
  for (std::size_t c = 0; c < candidates.size(); ++c)
    for (std::size_t d = 0; d < distributions.size(); ++d) {
      const std::size_t best = best_specialist(results, candidates.size(), d);
      DistributionScore score;
      score.distribution = distributions[d];
      score.adma = delivered(results[c][d]);
      score.best_specialist = inputs.specialists[best - candidates.size()].file.name;
      score.specialist = delivered(results[best][d]);
      const analysis::Ratio ratio = analysis::paired_ratio_of_means(
          score.adma, score.specialist, derive_seed(seed, 1000 + distribution_index(distributions[d])),
          kBootstrapReplicates);
      score.ratio = ratio.ratio;
      score.ratio_ci95 = ratio.ci95;
      std::size_t uniform = 0, decisions = 0;
      for (const auto& run : results[c][d]) {
        uniform += static_cast<std::size_t>(run.uniform_strategy_choices);
        decisions += static_cast<std::size_t>(run.uniform_strategy_choices + run.clustered_strategy_choices);
      }
      score.uniform_strategy_share = analysis::share_of(uniform, decisions);
      scores[c].push_back(std::move(score));
    }
}

std::vector<CandidateScore> candidates_of(const CalibrationConfig& config, const CalibrationInputs& inputs,
                                          const ga::GaState& state) {
  std::vector<CandidateScore> candidates;
  const auto add = [&](std::string source, const Thresholds& thresholds) {
    for (const auto& known : candidates)
      if (known.thresholds == thresholds) return;
    candidates.push_back({std::move(source), thresholds, {}, 0.0, 0.0, 0.0});
  };
  add("starting thresholds", starting_thresholds(inputs));
  for (const auto& row : state.history)
    add(fmt::format("best of generation {}", row.generation + 1), thresholds_of(inputs, row.best_genome));
  std::vector<Eigen::Index> order(static_cast<std::size_t>(state.population.fitness.size()));
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<Eigen::Index>(i);
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return state.population.fitness(a) > state.population.fitness(b);
  });
  for (std::size_t rank = 0; rank < std::min(order.size(), static_cast<std::size_t>(config.finalists)); ++rank)
    add(fmt::format("final generation rank {}", rank + 1),
        thresholds_of(inputs, state.population.genomes.row(order[rank]).transpose()));
  return candidates;
}

CalibrationResult rescore(const CalibrationConfig& config, const CalibrationInputs& inputs,
                          evaluators::TrialRunner& runner, const ga::GaState& state,
                          const SharedSpecialistRuns* shared) {
  CalibrationResult result;
  result.candidates = candidates_of(config, inputs, state);
  result.validation_seed = derive_seed(config.ga.seed, kValidationStream);
  std::vector<Thresholds> thresholds;
  for (const auto& candidate : result.candidates) thresholds.push_back(candidate.thresholds);
  std::vector<std::vector<DistributionScore>> scores;
  score_on(config, inputs, runner, thresholds, objective_distributions(), result.validation_seed, shared,
           "calibrate: re-scoring candidates on fresh seeds", scores);
  for (std::size_t c = 0; c < result.candidates.size(); ++c) {
    auto& candidate = result.candidates[c];
    candidate.distributions = std::move(scores[c]);
    candidate.worst_ratio = candidate.distributions.front().ratio;
    std::vector<std::size_t> uniform, decisions;
    for (const auto& score : candidate.distributions) {
      candidate.worst_ratio = std::min(candidate.worst_ratio, score.ratio);
      uniform.push_back(score.uniform_strategy_share.successes);
      decisions.push_back(score.uniform_strategy_share.trials);
    }
    candidate.share_misfit = share_misfit(uniform, decisions);
    candidate.objective =
        config.objective == CalibrationObjective::shares ? -candidate.share_misfit : candidate.worst_ratio;
    // Strictly better only: the starting thresholds (first) win ties.
    if (candidate.objective > result.candidates[result.chosen].objective) result.chosen = c;
  }
  // The validation distributions, for the starting and the chosen thresholds.
  std::vector<Thresholds> validated{result.candidates[0].thresholds};
  if (result.chosen != 0) validated.push_back(result.candidates[result.chosen].thresholds);
  score_on(config, inputs, runner, validated, validation_distributions(), result.validation_seed, shared,
           "calibrate: validation on jumble and mystery", scores);
  for (auto& score : scores[0]) result.candidates[0].distributions.push_back(score);
  if (result.chosen != 0)
    for (auto& score : scores[1]) result.candidates[result.chosen].distributions.push_back(score);
  return result;
}

}  // namespace

bool specialist_rescoring_stored(const CalibrationConfig& config, const std::vector<sim::FoundStrategy>& specialists,
                                 const std::string& directory) {
  const SharedSpecialistRuns shared(directory);
  const std::uint64_t seed = derive_seed(config.ga.seed, kValidationStream);
  return fs::exists(shared.path_of(rescoring_block(config, specialists, objective_distributions(), seed))) &&
         fs::exists(shared.path_of(rescoring_block(config, specialists, validation_distributions(), seed)));
}

namespace {

// ---------------------------------------------------------------------------
// Files

struct CalibrationPaths {
  explicit CalibrationPaths(const std::string& directory, const std::string& name)
      : config((fs::path(directory) / "config.yaml").string()),
        checkpoint((fs::path(directory) / "checkpoint.bin").string()),
        history((fs::path(directory) / "history.csv").string()),
        candidates((fs::path(directory) / "candidates.csv").string()),
        calibration((fs::path(directory) / "calibration.csv").string()),
        calibrated((fs::path(directory) / (name + ".yaml")).string()),
        report((fs::path(directory) / "report.md").string()) {}
  std::string config, checkpoint, history, candidates, calibration, calibrated, report;
};

std::string calibrated_name(const CalibrateRequest& request) {
  return request.name.empty() ? request.inputs.adma.file.name + "_calibrated" : request.name;
}

evaluators::OutputProvenance provenance_of(const CalibrateRequest& request) {
  evaluators::OutputProvenance provenance = request.provenance;
  provenance.scenario = request.config.scenario;
  provenance.seeds = fmt::format(
      "GA seed {}: its xoshiro256** stream draws every generation's trial seeds s; run r of distribution D (index in "
      "uniform..mystery) in the block of s uses derive_seed(derive_seed(s, D), r) for ADMA and every specialist; "
      "re-scoring and validation use the block of derive_seed({}, {:#x})",
      request.config.ga.seed, request.config.ga.seed, kValidationStream);
  provenance.strategies.clear();
  provenance.strategies.push_back(evaluators::record_of(request.inputs.adma));
  for (const auto& specialist : request.inputs.specialists)
    provenance.strategies.push_back(evaluators::record_of(specialist));
  return provenance;
}

std::string format_ci(double value, const analysis::Interval& ci) {
  return fmt::format("{:.3f} [{:.3f}, {:.3f}]", value, ci.low, ci.high);
}

std::string format_share(const analysis::Share& share) {
  if (share.trials == 0) return "no decisions";
  return fmt::format("{:.1f}% [{:.1f}, {:.1f}]", 100.0 * share.share, 100.0 * share.ci95_low, 100.0 * share.ci95_high);
}

std::string calibration_csv(const CalibrationResult& result) {
  // The thresholds by their gene names (history.csv's columns; a strategy file's keys carry them as comments).
  std::string csv = "thresholds,source,theta_1,theta_2,distribution,role,runs,adma_mean,best_specialist,"
                    "specialist_mean,ratio,ratio_ci95_low,ratio_ci95_high,uniform_strategy_choices,decisions,uniform_strategy_share,"
                    "uniform_strategy_share_ci95_low,uniform_strategy_share_ci95_high\n";
  const auto rows = [&](const char* label, const CandidateScore& candidate) {
    for (const auto& score : candidate.distributions) {
      const bool objective = std::find(objective_distributions().begin(), objective_distributions().end(),
                                       score.distribution) != objective_distributions().end();
      csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", label, candidate.source,
                         candidate.thresholds.pickup, candidate.thresholds.nest,
                         sim::distribution_name(score.distribution), objective ? "objective" : "validation",
                         score.adma.size(), mean_of(score.adma), score.best_specialist, mean_of(score.specialist),
                         score.ratio, score.ratio_ci95.low, score.ratio_ci95.high, score.uniform_strategy_share.successes,
                         score.uniform_strategy_share.trials, score.uniform_strategy_share.share, score.uniform_strategy_share.ci95_low,
                         score.uniform_strategy_share.ci95_high);
    }
  };
  rows("start", result.candidates[0]);
  rows("calibrated", result.candidates[result.chosen]);
  return csv;
}

std::string candidates_csv(const CalibrationResult& result) {
  std::string csv = "candidate,source,theta_1,theta_2,ratio_uniform,ratio_clustered,ratio_powerlaw,"
                    "objective,chosen,n,r,c_1,c_2,uniform_strategy_share_uniform,"
                    "uniform_strategy_share_clustered,uniform_strategy_share_powerlaw,share_misfit\n";
  for (std::size_t c = 0; c < result.candidates.size(); ++c) {
    const auto& candidate = result.candidates[c];
    const auto& t = candidate.thresholds;
    csv += fmt::format("{},{},{},{}", c + 1, candidate.source, t.pickup, t.nest);
    for (std::size_t d = 0; d < objective_distributions().size(); ++d)
      csv += fmt::format(",{}", candidate.distributions[d].ratio);
    csv += fmt::format(",{},{},{},{},{},{}", candidate.objective, c == result.chosen ? 1 : 0, t.exponent, t.radius,
                       t.pickup_count, t.nest_count);
    for (std::size_t d = 0; d < objective_distributions().size(); ++d)
      csv += fmt::format(",{}", candidate.distributions[d].uniform_strategy_share.share);
    csv += fmt::format(",{}\n", candidate.share_misfit);
  }
  return csv;
}

// The fit to Figure 2, said plainly: whether every share is within
// kShareTolerance of the paper's, and which are not.
std::string shares_fit_markdown(const CandidateScore& chosen, int runs) {
  const auto& t = chosen.thresholds;
  std::string text = fmt::format(
      "\n## Fit to the paper's Figure 2\n\nChosen settings: theta_1 {:.4g}, theta_2 {:.4g}, n {:.4g}, r {:.4g} m, "
      "c_1 {:.4g}, c_2 {:.4g}; misfit (sum of squared logit differences) {:.4f} on {} runs per distribution.\n\n"
      "| distribution | paper's CPFA_u share | ADMA's [95% CI] | within {:.0f} points |\n| --- | --- | --- | --- |\n",
      t.pickup, t.nest, t.exponent, t.radius, t.pickup_count, t.nest_count, chosen.share_misfit, runs,
      100 * kShareTolerance);
  std::string missed;
  for (std::size_t d = 0; d < std::size(kPaperUniformShares); ++d) {
    const auto& share = chosen.distributions[d].uniform_strategy_share;
    const bool within = std::abs(share.share - kPaperUniformShares[d]) <= kShareTolerance;
    if (!within)
      missed += fmt::format("{}{} ({:.1f}% against {:.2f}%)", missed.empty() ? "" : ", ",
                            sim::distribution_name(chosen.distributions[d].distribution), 100 * share.share,
                            100 * kPaperUniformShares[d]);
    text += fmt::format("| {} | {:.2f}% | {} | {} |\n", sim::distribution_name(chosen.distributions[d].distribution),
                        100 * kPaperUniformShares[d], format_share(share), within ? "yes" : "no");
  }
  text += missed.empty() ? "\nThis reading reaches the three shares at once.\n"
                         : "\nThis reading does not reach the three shares at once: the best fit found misses " +
                               missed + ".\n";
  return text;
}

std::string calibration_markdown(const CalibrateRequest& request, const ga::GaState& state,
                                 const CalibrationResult& result, const std::string& calibrated_file) {
  const auto& start = result.candidates[0];
  const auto& chosen = result.candidates[result.chosen];
  const bool shares = request.config.objective == CalibrationObjective::shares;
  std::string text = fmt::format(
      "# ADMA calibration of {}\n\n"
      "Objective: {} (specialists: {}), every algorithm on the same seeds; jumble "
      "and mystery are validation only. GA: population {}, {} generations done, {} block(s) of {} runs per "
      "distribution per generation. Candidates re-scored on {} fresh runs per distribution.\n\n"
      "| | theta_1 (pickup) | theta_2 (nest) | objective (re-scored) |\n| --- | --- | --- | --- |\n"
      "| start ({}) | {:.4g} | {:.4g} | {:.3f} |\n| calibrated ({}) | {:.4g} | {:.4g} | {:.3f} |\n\n"
      "Calibrated file: `{}`\n\n"
      "| distribution | role | best specialist | start ratio [95% CI] | calibrated ratio [95% CI] | calibrated CPFA_u "
      "share [95% CI] |\n| --- | --- | --- | --- | --- | --- |\n",
      request.inputs.adma.file.name,
      shares ? "ADMA's CPFA_u shares on uniform, clustered and powerlaw against the paper's Figure 2 (99.7 / 8.96 / "
               "24.13%): minus the sum of squared differences of their logits (the objective column); the ratios "
               "to the best specialist are reported beside"
             : "the worst over uniform, clustered and powerlaw of ADMA's mean resources delivered divided by the "
               "best CPFA specialist's mean on that distribution",
      specialist_names(request.inputs), state.settings.population, state.generation,
      state.settings.trials, request.config.runs, request.config.validation_runs, start.source, start.thresholds.pickup,
      start.thresholds.nest, start.objective, chosen.source, chosen.thresholds.pickup, chosen.thresholds.nest,
      chosen.objective, fs::path(calibrated_file).filename().string());
  for (std::size_t d = 0; d < chosen.distributions.size(); ++d) {
    const auto& score = chosen.distributions[d];
    const auto& before = start.distributions[d];
    text += fmt::format("| {} | {} | {} | {} | {} | {} |\n", sim::distribution_name(score.distribution),
                        d < objective_distributions().size() ? "objective" : "validation", score.best_specialist,
                        format_ci(before.ratio, before.ratio_ci95), format_ci(score.ratio, score.ratio_ci95),
                        format_share(score.uniform_strategy_share));
  }
  text += "\nRatios: mean over runs; CIs: bootstrap over runs (ADMA's and the specialist's runs resampled together), "
          "Wilson for the share. `history.csv` has the GA's generations, `candidates.csv` every candidate.\n";
  if (shares) text += shares_fit_markdown(chosen, request.config.validation_runs);
  return text;
}

std::string calibrated_yaml(const CalibrateRequest& request, const CalibrationResult& result,
                            const std::string& directory) {
  const auto& settings = std::get<sim::AdmaSettings>(request.inputs.adma.file.strategy);
  const auto& chosen = result.candidates[result.chosen];
  std::string text = evaluators::provenance_comment(provenance_of(request));
  if (request.config.objective == CalibrationObjective::shares)
    text += fmt::format(
        "# calibrated by forage calibrate --objective shares from {} ({}): CPFA_u shares {:.2f} / {:.2f} / {:.2f}% on "
        "uniform / clustered / powerlaw (the paper: 99.7 / 8.96 / 24.13), logit misfit {:.4f} on {} fresh runs per "
        "distribution, against {:.4f} for the starting settings\n",
        request.inputs.adma.path, chosen.source, 100 * chosen.distributions[0].uniform_strategy_share.share,
        100 * chosen.distributions[1].uniform_strategy_share.share, 100 * chosen.distributions[2].uniform_strategy_share.share,
        chosen.share_misfit, request.config.validation_runs, result.candidates[0].share_misfit);
  else
    text += fmt::format(
        "# calibrated by forage calibrate from {} ({}): objective (worst ratio to the best specialist over uniform, "
        "clustered, powerlaw) {:.4f} on {} fresh runs per distribution, against {:.4f} for the starting thresholds\n",
        request.inputs.adma.path, chosen.source, chosen.objective, request.config.validation_runs,
        result.candidates[0].objective);
  text += sim::adma_strategy_to_yaml(calibrated_name(request), path_relative_to(settings.uniform_strategy_file, directory),
                                     path_relative_to(settings.clustered_strategy_file, directory),
                                     std::get<sim::AdmaSettings>(adma_with(request.inputs, chosen.thresholds)));
  return text;
}

}  // namespace

namespace {

std::string calibration_context(const CalibrationConfig& config, const CalibrationInputs& inputs) {
  const auto joined = [](const std::vector<std::string>& items) {
    std::string text;
    for (const auto& item : items) text += (text.empty() ? "" : " ") + item;
    return text;
  };
  std::string context = fmt::format("calibration_runs: {}\nvalidation_runs: {}\ncalibration_finalists: {}\n",
                                    config.runs, config.validation_runs, config.finalists);
  // Only when not the default, so a worst-ratio calibration started before the key existed still resumes.
  if (config.objective != CalibrationObjective::worst_ratio)
    context += fmt::format("objective: {}\n", calibration_objective_name(config.objective));
  context += fmt::format("adma: \"{}\"\nadma_hashes: \"{}\"\n", inputs.adma.file.name, joined(inputs.adma.hashes));
  for (std::size_t k = 0; k < inputs.specialists.size(); ++k)
    context += fmt::format("specialist_{}: \"{} {}\"\n", k + 1, inputs.specialists[k].file.name,
                           joined(inputs.specialists[k].hashes));
  return context + sim::scenario_to_yaml(config.scenario);
}

}  // namespace

std::string calibration_config_text(const CalibrationConfig& config, const CalibrationInputs& inputs) {
  return ga::config_text(ga::GaState::start(config.ga, calibration_context(config, inputs)));
}

void check_calibration_directory(const CalibrateRequest& request) {
  std::error_code error;
  if (!fs::exists(request.directory, error)) return;
  if (!fs::is_directory(request.directory, error))
    throw InputError(fmt::format("--out {}: exists and is not a directory", request.directory));
  const CalibrationPaths paths(request.directory, calibrated_name(request));
  if (!fs::exists(paths.checkpoint)) {
    // Killed (or out of disk space) before its first checkpoint: started afresh.
    if (!holds_only_startup_files(request.directory, {"config.yaml"}))
        throw InputError(fmt::format("--out {}: the directory is not empty and holds no calibration; nothing was "
                                     "changed (use another --out)",
                                     request.directory));
    return;
  }
  const ga::GaState state = ga::load_checkpoint(paths.checkpoint);
  const auto changes = ga::changed_config_keys(ga::config_text(state),
                                               calibration_config_text(request.config, request.inputs));
  if (!changes.empty()) {
    std::string listed;
    for (const auto& change : changes) listed += fmt::format("\n  {}: {} -> {}", change.key, change.before, change.after);
    throw InputError(fmt::format("--out {}: holds a calibration of other inputs (checkpoint -> now):{}\nnothing was "
                                 "changed; use another --out",
                                 request.directory, listed));
  }
  if (state.gene_names.size() > 0 &&
      state.gene_names != calibration_genome_spec(reading_of(request.inputs)).names())
    throw_input_error(paths.checkpoint, 0, "the checkpoint's genes are not those of the ADMA file's reading");
}

CalibrateOutcome run_calibration(const CalibrateRequest& request) {
  check_calibration_directory(request);
  const RunLock lock(request.directory, "forage calibrate --out " + request.directory, true);
  const CalibrationPaths paths(request.directory, calibrated_name(request));
  CalibrateOutcome outcome;
  outcome.calibrated_file = paths.calibrated;
  const std::string config_text = calibration_config_text(request.config, request.inputs);
  const std::string head = evaluators::provenance_comment(provenance_of(request));
  if (fs::exists(paths.checkpoint)) {
    outcome.state = ga::load_checkpoint(paths.checkpoint);
    outcome.resumed_at = outcome.state.generation;
    if (fs::exists(paths.report)) {
      outcome.already_complete = true;
      return outcome;
    }
  } else {
    outcome.state = ga::GaState::start(request.config.ga, calibration_context(request.config, request.inputs));
    write_file_atomically(paths.config, head + "# forage calibrate: the resolved configuration\n" + config_text);
    ga::save_checkpoint(paths.checkpoint, outcome.state);
  }

  const auto runner = evaluators::make_trial_runner(request.threads);
  CalibrationProblem problem(request.config, request.inputs, *runner);
  const auto& settings = outcome.state.settings;
  ProgressBar progress(fmt::format("calibrate {}", request.inputs.adma.file.name),
                       std::max(0, settings.generations - outcome.state.generation) *
                           problem.trials_per_evaluation(settings.population, settings.trials));
  problem.set_on_trial_done([&progress] { progress.advance(); });
  set_interrupt_hint(fmt::format("forage: the last completed generation is saved. Continue with the same command.\n"));
  const auto after_generation = [&](const ga::GaState& state) {
    ga::save_checkpoint(paths.checkpoint, state);
    write_file_atomically(paths.history, head + ga::history_csv(state.history, state.gene_names));
    progress.set_status(fmt::format("generation {}/{} {} {:.3f}", state.generation, state.settings.generations,
                                    request.config.objective == CalibrationObjective::shares ? "minus share misfit"
                                                                                              : "worst ratio",
                                    state.history.back().best));
    return !interrupt_requested();
  };
  ga::StopReason reason = ga::StopReason::none;
  try {
    reason = evaluators::run_optimizer("ga", problem, outcome.state, after_generation);
  } catch (const Interrupted&) {
    progress.finish();
    outcome.state = ga::load_checkpoint(paths.checkpoint);
    outcome.interrupted = true;
    return outcome;
  }
  progress.finish();
  if (reason == ga::StopReason::requested && outcome.state.generation < outcome.state.settings.generations) {
    outcome.interrupted = true;
    return outcome;
  }
  try {
    const std::optional<SharedSpecialistRuns> shared =
        request.shared_specialist_runs.empty() ? std::nullopt
                                               : std::optional(SharedSpecialistRuns(request.shared_specialist_runs));
    outcome.result = rescore(request.config, request.inputs, *runner, outcome.state, shared ? &*shared : nullptr);
  } catch (const Interrupted&) {
    outcome.interrupted = true;  // the GA is complete; re-scoring runs again on the next start
    return outcome;
  }
  const auto& result = *outcome.result;
  write_file_atomically(paths.candidates, head + candidates_csv(result));
  write_file_atomically(paths.calibration, head + calibration_csv(result));
  write_file_atomically(paths.calibrated, calibrated_yaml(request, result, request.directory));
  if (!request.library_copy.empty())
    write_file_atomically(request.library_copy,
                          calibrated_yaml(request, result, fs::path(request.library_copy).parent_path().string()));
  // Last: report.md marks the calibration complete.
  write_file_atomically(paths.report, calibration_markdown(request, outcome.state, result, paths.calibrated));
  return outcome;
}

}  // namespace forage::experiments
