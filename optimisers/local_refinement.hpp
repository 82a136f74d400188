#pragma once
// `forage refine`: NLopt derivative-free local refinement (BOBYQA or Sbplx) of
// a CPFA parameter set under FIXED trial seeds, then a fair report: the
// original and the refined set re-measured on FRESH seeds that the optimiser
// never saw (optimising on fixed seeds overfits to them; only the fresh
// measurement says whether the gain is real).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "analysis/statistics.hpp"
#include "evaluators/trial_runner.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"

namespace forage::evaluators {

struct RefinementSettings {
  std::string algorithm = "bobyqa";  // bobyqa (NLopt LN_BOBYQA) | sbplx (LN_SBPLX)
  int budget = 100;                  // objective evaluations (each = `trials` simulations)
  int trials = 8;                    // fixed seeds the objective averages over
  int report_trials = 30;            // fresh seeds for the before/after report
  std::uint64_t seed = 1;            // optimisation seeds derive_seed(seed, t); report seeds from another stream
  double initial_step = 0.05;        // NLopt's first step, as a fraction of each parameter's range
};

struct RefinementResult {
  sim::CpfaParameters original;
  sim::CpfaParameters refined;  // the best point the optimiser evaluated
  double original_fixed_fitness = 0.0;  // mean on the optimisation seeds
  double refined_fixed_fitness = 0.0;
  int evaluations = 0;
  std::vector<std::uint64_t> optimisation_seeds;
  std::vector<std::uint64_t> report_seeds;      // disjoint from optimisation_seeds
  std::vector<double> original_fresh;           // delivered per report seed
  std::vector<double> refined_fresh;
  analysis::Summary original_summary;  // its ci95 the bootstrap percentile interval
  analysis::Summary refined_summary;
  analysis::WelchResult welch;  // refined against original, on the fresh seeds
};

// Throws InputError for an unknown algorithm or a budget/trial count < 1
// (report_trials < 2). `on_evaluation(evaluation, best_fixed_fitness)` is
// called after each objective evaluation.
RefinementResult refine_cpfa(const sim::Scenario& scenario, sim::Distribution distribution,
                             const sim::CpfaParameters& start, const RefinementSettings& settings, TrialRunner& runner,
                             const std::function<void(int, double)>& on_evaluation = {});

// Seeds for the fresh report: a separate stream of `seed`, never equal to
// trial_seeds(seed, n).
std::vector<std::uint64_t> report_seeds(std::uint64_t seed, int trials);

}  // namespace forage::evaluators
