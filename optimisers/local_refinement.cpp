// forage refine: NLopt BOBYQA/Sbplx local refinement of CPFA parameters under fixed trial seeds.
#include "optimisers/local_refinement.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "core/input_error.hpp"
#include "core/random.hpp"
#include "evaluators/cpfa_problem.hpp"
#include "evaluators/strategy_evaluation.hpp"
#include "ga/problem.hpp"

namespace forage::evaluators {

std::vector<std::uint64_t> report_seeds(std::uint64_t seed, int trials) {
  // Stream index far from 0..trials-1 of trial_seeds(seed, .): a different
  // base seed, so the two seed lists are independent draws.
  return trial_seeds(derive_seed(seed, 0x7265706f7274ULL /* "report" */), trials);
}

namespace {

std::vector<double> delivered(const std::vector<sim::RunResult>& results) {
  std::vector<double> values;
  for (const auto& result : results) values.push_back(result.resources_delivered);
  return values;
}

std::vector<double> run_on(const sim::Scenario& scenario, sim::Distribution distribution,
                           const sim::CpfaParameters& parameters, const std::vector<std::uint64_t>& seeds,
                           TrialRunner& runner) {
  const sim::Strategy strategy = parameters;
  std::vector<TrialTask> tasks;
  for (const auto seed : seeds) tasks.push_back({&strategy, distribution, seed});
  return delivered(runner.run(scenario, tasks));
}

}  // namespace

RefinementResult refine_cpfa(const sim::Scenario& scenario, sim::Distribution distribution,
                             const sim::CpfaParameters& start, const RefinementSettings& settings, TrialRunner& runner,
                             const std::function<void(int, double)>& on_evaluation) {
  nlopt::algorithm algorithm;
  if (settings.algorithm == "bobyqa")
    algorithm = nlopt::LN_BOBYQA;
  else if (settings.algorithm == "sbplx")
    algorithm = nlopt::LN_SBPLX;
  else
    throw InputError(fmt::format("--optimizer {}: expected nlopt:LN_BOBYQA or nlopt:LN_SBPLX", settings.algorithm));
  if (settings.budget < 1) throw InputError(fmt::format("--budget {}: must be at least 1", settings.budget));
  // BOBYQA first evaluates 2n + 1 points to build its model; a smaller budget
  // would end before a single step and return the start unchanged.
  const int bobyqa_minimum = 2 * static_cast<int>(sim::cpfa_parameter_info().size()) + 1;
  if (algorithm == nlopt::LN_BOBYQA && settings.budget < bobyqa_minimum)
    throw InputError(fmt::format("--budget {}: BOBYQA needs at least {} evaluations (2 x {} parameters + 1) before its "
                                 "first step; give --budget {} or more, or --optimizer nlopt:LN_SBPLX",
                                 settings.budget, bobyqa_minimum, bobyqa_minimum / 2, bobyqa_minimum));
  if (settings.trials < 1) throw InputError(fmt::format("--trials {}: must be at least 1", settings.trials));
  if (settings.report_trials < 2)
    throw InputError(fmt::format("--report-trials {}: must be at least 2", settings.report_trials));

  RefinementResult result;
  result.original = start;
  result.optimisation_seeds = trial_seeds(settings.seed, settings.trials);
  result.report_seeds = report_seeds(settings.seed, settings.report_trials);

  const ga::GenomeSpec& spec = cpfa_genome_spec();
  const auto genes = static_cast<unsigned>(spec.size());
  CpfaProblem problem(scenario, distribution, runner);
  Eigen::MatrixXd genome(1, spec.size());
  Eigen::MatrixXd scores;
  Eigen::VectorXd fitness;

  struct Objective {
    std::function<double(const std::vector<double>&)> evaluate;
  } objective;
  double best_fitness = 0.0;
  bool have_best = false;
  Eigen::VectorXd best_genome = genome_from_cpfa(start);
  objective.evaluate = [&](const std::vector<double>& x) {
    for (Eigen::Index g = 0; g < spec.size(); ++g)
      genome(0, g) = std::clamp(x[static_cast<std::size_t>(g)], spec.low()(g), spec.high()(g));
    ga::evaluate_checked(problem, genome, result.optimisation_seeds, scores);
    ga::mean_fitness(scores, fitness);
    ++result.evaluations;
    if (!have_best || fitness(0) > best_fitness) {
      have_best = true;
      best_fitness = fitness(0);
      best_genome = genome.row(0).transpose();
    }
    if (on_evaluation) on_evaluation(result.evaluations, best_fitness);
    return fitness(0);
  };

  nlopt::opt optimiser(algorithm, genes);
  optimiser.set_lower_bounds(std::vector<double>(spec.low().data(), spec.low().data() + genes));
  optimiser.set_upper_bounds(std::vector<double>(spec.high().data(), spec.high().data() + genes));
  optimiser.set_maxeval(settings.budget);
  std::vector<double> step;
  for (Eigen::Index g = 0; g < spec.size(); ++g) step.push_back(settings.initial_step * spec.range()(g));
  optimiser.set_initial_step(step);
  optimiser.set_max_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* data) {
        return static_cast<Objective*>(data)->evaluate(x);
      },
      &objective);
  // The original on the fixed seeds, measured on its own: BOBYQA may move a
  // start point that lies within one step of a bound before evaluating it.
  // It counts towards the budget and is the best point so far.
  std::vector<double> x = sim::to_vector(start);
  for (Eigen::Index g = 0; g < spec.size(); ++g)
    x[static_cast<std::size_t>(g)] = std::clamp(x[static_cast<std::size_t>(g)], spec.low()(g), spec.high()(g));
  result.original_fixed_fitness = objective.evaluate(x);
  if (settings.budget > 1) optimiser.set_maxeval(settings.budget - 1);
  double final_value = 0.0;
  if (settings.budget > 1) {
    try {
      optimiser.optimize(x, final_value);
    } catch (const nlopt::roundoff_limited&) {
      // converged as far as floating point allows: keep the best seen
    }
  }
  result.refined = cpfa_from_genome(best_genome);
  result.refined_fixed_fitness = best_fitness;

  result.original_fresh = run_on(scenario, distribution, result.original, result.report_seeds, runner);
  result.refined_fresh = run_on(scenario, distribution, result.refined, result.report_seeds, runner);
  // The bootstrap interval, as evaluate's, resampled with a stream of the seed.
  const std::uint64_t bootstrap_seed = derive_seed(settings.seed, 0x424f4f54ULL /* "BOOT" */);
  result.original_summary = analysis::summarise_with_bootstrap_ci(result.original_fresh, bootstrap_seed);
  result.refined_summary = analysis::summarise_with_bootstrap_ci(result.refined_fresh, bootstrap_seed);
  result.welch = analysis::welch_t_test(result.refined_fresh, result.original_fresh);
  return result;
}

}  // namespace forage::evaluators
