#pragma once
// Analytic problems for testing and tuning the GA: the same Problem contract
// as the CPFA evaluator, so the engine is exercised exactly as it runs on the
// simulator. The GA maximises, so each returns the negated classic function
// (best possible fitness 0, at the optimum).
#include <cstdint>
#include <span>
#include <string>

#include "ga/problem.hpp"

namespace forage::evaluators {

struct TestProblemSettings {
  int dimension = 7;      // genes, named x0, x1, ...
  double low = -5.12;     // every gene's bounds
  double high = 5.12;
  double optimum = 0.0;   // every coordinate of the optimum (shifted functions: optimum != centre)
};

// fitness = -sum (x_i - optimum)^2; every trial gives the same score.
class SphereProblem : public ga::Problem {
 public:
  explicit SphereProblem(const TestProblemSettings& settings = {});
  const ga::GenomeSpec& spec() const override { return spec_; }
  void evaluate(const Eigen::MatrixXd& genomes, std::span<const std::uint64_t> trial_seeds,
                Eigen::MatrixXd& trial_scores) override;
  std::string name() const override { return "sphere"; }
  double value(const Eigen::Ref<const Eigen::VectorXd>& genome) const;

 private:
  TestProblemSettings settings_;
  ga::GenomeSpec spec_;
};

// fitness = -(10 n + sum (z_i^2 - 10 cos(2 pi z_i))), z = x - optimum:
// many regular local optima around the global one.
class RastriginProblem : public ga::Problem {
 public:
  explicit RastriginProblem(const TestProblemSettings& settings = {});
  const ga::GenomeSpec& spec() const override { return spec_; }
  void evaluate(const Eigen::MatrixXd& genomes, std::span<const std::uint64_t> trial_seeds,
                Eigen::MatrixXd& trial_scores) override;
  std::string name() const override { return "rastrigin"; }
  double value(const Eigen::Ref<const Eigen::VectorXd>& genome) const;

 private:
  TestProblemSettings settings_;
  ga::GenomeSpec spec_;
};

// Another problem plus Gaussian noise: score = inner score + N(0, noise_sd),
// the noise drawn from a stream that depends only on (trial seed, genome
// bits), like a simulator run: the same genome on the same seed always scores
// the same, wherever it sits in the batch.
class NoisyProblem : public ga::Problem {
 public:
  NoisyProblem(ga::Problem& inner, double noise_sd);
  const ga::GenomeSpec& spec() const override { return inner_.spec(); }
  void evaluate(const Eigen::MatrixXd& genomes, std::span<const std::uint64_t> trial_seeds,
                Eigen::MatrixXd& trial_scores) override;
  std::string name() const override { return "noisy " + inner_.name(); }

 private:
  ga::Problem& inner_;
  double noise_sd_;
};

}  // namespace forage::evaluators
