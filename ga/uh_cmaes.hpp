#pragma once
// CMA-ES with uncertainty handling (UH-CMA-ES, after Hansen, Niederberger,
// Guzzella and Koumoutsakos 2009, "A method for handling uncertainty in
// evolutionary optimization"): `forage evolve --optimizer uh-cmaes`.
//
// The CMA-ES is the standard (mu/mu_w, lambda) one with cumulative step-size
// adaptation, rank-one and rank-mu covariance updates (Hansen's tutorial
// defaults), searching the GA encoding's coordinates scaled to [0, 1]
// (GenomeSpec::to_unit for `scaled`, linear for `natural`); a sample outside
// is reflected back in. lambda = the GA's population; the first mean is the
// GA's initial draw of one genome, the first step size 0.3.
//
// Uncertainty handling, every generation:
//   1. draw 2 n fresh common seeds (n = the current evaluations per candidate,
//      starting at the GA's `trials`); every candidate runs the first n;
//   2. re-evaluate the first lambda_r = max(2, round(lambda / 10)) candidates
//      on the other n seeds (a fresh look at the same genomes);
//   3. rank the lambda first values and the lambda_r new ones together and
//      measure the rank changes of the re-evaluated ones against what random
//      ranks would give (theta = 0.2): s > 0 means noise decides the ranking;
//   4. s > 0: n grows by a factor alpha = 1.5 (up to 4 x trials; there, the
//      step size grows instead, by 1 + 2 / (genes + 10)); s <= 0: n shrinks by
//      alpha^(1/4) (down to 1);
//   5. a re-evaluated candidate's fitness is the mean of its 2 n trials; the
//      CMA-ES update ranks the candidates on it.
// Its whole state (mean, step size, paths, covariance, n) is saved in
// GaState::optimizer_state after every generation, so a run resumes bit for
// bit; the history, best-so-far record and stop criteria are the GA's.
#include <functional>
#include <string>
#include <vector>

#include "ga/algorithm.hpp"
#include "ga/problem.hpp"

namespace forage::ga {

// Runs from `state` (fresh, or loaded from a checkpoint of a uh-cmaes run)
// until its stop criterion; `after_generation` as GeneticAlgorithm::run.
StopReason run_uh_cmaes(Problem& problem, GaState& state,
                        const std::function<bool(const GaState&)>& after_generation = {});

// The uncertainty measure s of step 3: `first` holds every candidate's
// fitness, `again` the re-evaluated ones' (candidates 0 .. again.size() - 1)
// new fitness. Positive: the re-evaluations moved ranks more than chance
// would at the theta quantile, noise decides; negative: the ranking stands.
double uh_cmaes_noise_measure(const std::vector<double>& first, const std::vector<double>& again);

// lambda_r: how many candidates of a population of `population` are re-evaluated each generation.
int uh_cmaes_reevaluated(int population);

// The candidate evaluations per genome the next generation will use (n above),
// read from a uh-cmaes state; the GA's trials before the first generation.
double uh_cmaes_evaluations_per_candidate(const GaState& state);

}  // namespace forage::ga
