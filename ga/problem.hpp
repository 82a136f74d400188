#pragma once
// The problem contract (after pagmo2): a genome spec (names and bounds) and a
// batch fitness. The GA only ever calls a problem through evaluate_checked(),
// which verifies sizes, bounds and scores once, centrally, so a problem's own
// code stays small.
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "ga/genome.hpp"

namespace forage::ga {

class Problem {
 public:
  virtual ~Problem() = default;

  virtual const GenomeSpec& spec() const = 0;

  // Evaluates every row of `genomes` (individuals x genes, each in bounds) on
  // every trial seed: trial_scores(i, t) = score of genome i on trial_seeds[t],
  // larger is better. All genomes share the same seeds (common random
  // numbers). `trial_scores` arrives sized individuals x trials; fill every
  // entry with a finite value. A score must depend only on (genome, seed), not
  // on the row position or the thread count.
  virtual void evaluate(const Eigen::MatrixXd& genomes, std::span<const std::uint64_t> trial_seeds,
                        Eigen::MatrixXd& trial_scores) = 0;

  // For error messages.
  virtual std::string name() const { return "problem"; }
};

// A problem broke its contract (wrong shape, non-finite score) or was handed
// genomes that break theirs. A programming error, not bad user input.
class ProblemError : public std::runtime_error {
 public:
  explicit ProblemError(const std::string& message) : std::runtime_error(message) {}
};

// Checks the genomes (columns = genes, every value in bounds) and seeds (at
// least one), sizes `trial_scores`, calls problem.evaluate(), then checks the
// result is still individuals x trials and every score is finite. Throws
// ProblemError naming the problem, individual and gene or trial.
void evaluate_checked(Problem& problem, const Eigen::MatrixXd& genomes, std::span<const std::uint64_t> trial_seeds,
                      Eigen::MatrixXd& trial_scores);

// fitness(i) = mean of trial_scores.row(i), summed in trial order (a plain
// loop, so the value does not depend on Eigen's vectorisation).
void mean_fitness(const Eigen::MatrixXd& trial_scores, Eigen::VectorXd& fitness);

}  // namespace forage::ga
