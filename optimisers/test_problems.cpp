// Analytic GA problems (known optima) that the optimisers are tested and tuned on.
#include "optimisers/test_problems.hpp"

#include <bit>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/random.hpp"

namespace forage::evaluators {

static ga::GenomeSpec box_spec(const TestProblemSettings& settings) {
  std::vector<ga::GeneSpec> genes;
  for (int i = 0; i < settings.dimension; ++i) genes.push_back({fmt::format("x{}", i), settings.low, settings.high});
  return ga::GenomeSpec(std::move(genes));
}

SphereProblem::SphereProblem(const TestProblemSettings& settings) : settings_(settings), spec_(box_spec(settings)) {}

double SphereProblem::value(const Eigen::Ref<const Eigen::VectorXd>& genome) const {
  double sum = 0.0;
  for (Eigen::Index g = 0; g < genome.size(); ++g) {
    const double z = genome(g) - settings_.optimum;
    sum += z * z;
  }
  return -sum;
}

void SphereProblem::evaluate(const Eigen::MatrixXd& genomes, std::span<const std::uint64_t>,
                             Eigen::MatrixXd& trial_scores) {
  for (Eigen::Index i = 0; i < genomes.rows(); ++i) trial_scores.row(i).setConstant(value(genomes.row(i).transpose()));
}

RastriginProblem::RastriginProblem(const TestProblemSettings& settings)
    : settings_(settings), spec_(box_spec(settings)) {}

double RastriginProblem::value(const Eigen::Ref<const Eigen::VectorXd>& genome) const {
  double sum = 10.0 * static_cast<double>(genome.size());
  for (Eigen::Index g = 0; g < genome.size(); ++g) {
    const double z = genome(g) - settings_.optimum;
    sum += z * z - 10.0 * std::cos(2.0 * std::numbers::pi * z);
  }
  return -sum;
}

void RastriginProblem::evaluate(const Eigen::MatrixXd& genomes, std::span<const std::uint64_t>,
                                Eigen::MatrixXd& trial_scores) {
  for (Eigen::Index i = 0; i < genomes.rows(); ++i) trial_scores.row(i).setConstant(value(genomes.row(i).transpose()));
}

NoisyProblem::NoisyProblem(ga::Problem& inner, double noise_sd) : inner_(inner), noise_sd_(noise_sd) {}

void NoisyProblem::evaluate(const Eigen::MatrixXd& genomes, std::span<const std::uint64_t> trial_seeds,
                            Eigen::MatrixXd& trial_scores) {
  inner_.evaluate(genomes, trial_seeds, trial_scores);
  for (Eigen::Index i = 0; i < genomes.rows(); ++i) {
    std::uint64_t genome_key = 0;
    for (Eigen::Index g = 0; g < genomes.cols(); ++g)
      genome_key = derive_seed(genome_key, std::bit_cast<std::uint64_t>(genomes(i, g)));
    for (std::size_t t = 0; t < trial_seeds.size(); ++t) {
      Random random(derive_seed(trial_seeds[t], genome_key));
      trial_scores(i, static_cast<Eigen::Index>(t)) += random.normal(0.0, noise_sd_);
    }
  }
}

}  // namespace forage::evaluators
