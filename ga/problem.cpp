#include "ga/problem.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace forage::ga {

void evaluate_checked(Problem& problem, const Eigen::MatrixXd& genomes, std::span<const std::uint64_t> trial_seeds,
                      Eigen::MatrixXd& trial_scores) {
  const GenomeSpec& spec = problem.spec();
  if (genomes.cols() != spec.size())
    throw ProblemError(fmt::format("{}: genomes have {} genes, the problem has {}", problem.name(), genomes.cols(),
                                   spec.size()));
  if (trial_seeds.empty()) throw ProblemError(fmt::format("{}: no trial seeds to evaluate on", problem.name()));
  for (Eigen::Index i = 0; i < genomes.rows(); ++i)
    for (Eigen::Index g = 0; g < genomes.cols(); ++g) {
      const double value = genomes(i, g);
      if (!std::isfinite(value) || value < spec.low()(g) || value > spec.high()(g))
        throw ProblemError(fmt::format("{}: individual {} gene '{}' = {} is outside [{}, {}]", problem.name(), i,
                                       spec.gene(g).name, value, spec.low()(g), spec.high()(g)));
    }
  const auto trials = static_cast<Eigen::Index>(trial_seeds.size());
  trial_scores.resize(genomes.rows(), trials);
  // NaN marks "not filled in", so a problem that skips an entry is caught.
  trial_scores.setConstant(std::numeric_limits<double>::quiet_NaN());
  problem.evaluate(genomes, trial_seeds, trial_scores);
  if (trial_scores.rows() != genomes.rows() || trial_scores.cols() != trials)
    throw ProblemError(fmt::format("{}: returned {} x {} scores for {} individuals x {} trials", problem.name(),
                                   trial_scores.rows(), trial_scores.cols(), genomes.rows(), trials));
  for (Eigen::Index i = 0; i < trial_scores.rows(); ++i)
    for (Eigen::Index t = 0; t < trials; ++t)
      if (!std::isfinite(trial_scores(i, t)))
        throw ProblemError(fmt::format("{}: score of individual {} on trial {} (seed {}) is {} (not set or not finite)",
                                       problem.name(), i, t, trial_seeds[static_cast<std::size_t>(t)],
                                       trial_scores(i, t)));
}

void mean_fitness(const Eigen::MatrixXd& trial_scores, Eigen::VectorXd& fitness) {
  fitness.resize(trial_scores.rows());
  const Eigen::Index trials = trial_scores.cols();
  for (Eigen::Index i = 0; i < trial_scores.rows(); ++i) {
    double sum = 0.0;
    for (Eigen::Index t = 0; t < trials; ++t) sum += trial_scores(i, t);
    fitness(i) = trials > 0 ? sum / static_cast<double>(trials) : 0.0;
  }
}

}  // namespace forage::ga
