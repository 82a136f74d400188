#include "evaluators/cpfa_problem.hpp"

#include <chrono>

#include <fmt/format.h>

namespace forage::evaluators {

namespace {

ga::GenomeSpec make_cpfa_genome_spec() {
  std::vector<ga::GeneSpec> genes;
  for (const auto& info : sim::cpfa_parameter_info()) {
    ga::GeneSpec gene{info.symbol, info.low, info.high};
    const std::string symbol = info.symbol;
    if (symbol == "lambda_id") {
      gene.draw = ga::InitialDraw::exponential;
      gene.rate = 5.0;
    } else if (symbol == "lambda_pd") {
      gene.draw = ga::InitialDraw::exponential;
      gene.rate = 10.0;
    }
    // Knees for the scaled encoding: where foragers forage, these genes are
    // small. A robot that gives up with p_r = 0.05 per search step rarely finds
    // anything (most of a uniform draw scores zero), and the published sets
    // have p_r ~ 0, omega 0.02-0.24 of 4 pi, lambda_id 0.07-2.5 and lambda_pd
    // 0.25-2 of 20. Logarithmic search coordinates give that region about half
    // of each gene's search range instead of a few per cent.
    if (symbol == "p_r") gene.knee = 1e-3;
    if (symbol == "omega" || symbol == "lambda_id" || symbol == "lambda_pd") gene.knee = 0.01;
    genes.push_back(gene);
  }
  return ga::GenomeSpec(std::move(genes));
}

}  // namespace

const ga::GenomeSpec& cpfa_genome_spec() {
  static const ga::GenomeSpec spec = make_cpfa_genome_spec();
  return spec;
}

sim::CpfaParameters cpfa_from_genome(const Eigen::Ref<const Eigen::VectorXd>& genome) {
  return sim::cpfa_from_vector(std::vector<double>(genome.data(), genome.data() + genome.size()));
}

Eigen::VectorXd genome_from_cpfa(const sim::CpfaParameters& parameters) {
  const std::vector<double> values = sim::to_vector(parameters);
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

CpfaProblem::CpfaProblem(sim::Scenario scenario, sim::Distribution distribution, TrialRunner& runner)
    : scenario_(std::move(scenario)), distribution_(distribution), runner_(runner) {}

std::string CpfaProblem::name() const {
  return fmt::format("CPFA on {}", sim::distribution_name(distribution_));
}

void CpfaProblem::evaluate(const Eigen::MatrixXd& genomes, std::span<const std::uint64_t> trial_seeds,
                           Eigen::MatrixXd& trial_scores) {
  const auto individuals = static_cast<std::size_t>(genomes.rows());
  const std::size_t trials = trial_seeds.size();
  // Every strategy exists before any task points at it (no reallocation after).
  strategies_.clear();
  strategies_.reserve(individuals);
  for (Eigen::Index i = 0; i < genomes.rows(); ++i)
    strategies_.emplace_back(cpfa_from_genome(genomes.row(i).transpose()));
  tasks_.clear();
  tasks_.reserve(individuals * trials);
  for (std::size_t i = 0; i < individuals; ++i)
    for (std::size_t t = 0; t < trials; ++t) tasks_.push_back({&strategies_[i], distribution_, trial_seeds[t]});

  const auto started = std::chrono::steady_clock::now();
  const std::vector<sim::RunResult> results = runner_.run(scenario_, tasks_, on_trial_done_);
  simulation_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  trials_run_ += static_cast<std::int64_t>(results.size());

  for (std::size_t i = 0; i < individuals; ++i)
    for (std::size_t t = 0; t < trials; ++t)
      trial_scores(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(t)) =
          static_cast<double>(results[i * trials + t].resources_delivered);
}

}  // namespace forage::evaluators
