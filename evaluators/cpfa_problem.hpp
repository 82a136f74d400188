#pragma once
// The CPFA as a GA problem: genome = the 7 CPFA parameters (docs/model.md section 4, in
// the order of sim::cpfa_parameter_info()), fitness = mean resources delivered
// over the generation's trial seeds on one scenario and distribution.
#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "evaluators/trial_runner.hpp"
#include "ga/problem.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"

namespace forage::evaluators {

// The genome spec of docs/model.md section 4: bounds from cpfa_parameter_info(); the
// initial draw is U(low, high) for every gene except lambda_id ~ Exp(rate 5)
// and lambda_pd ~ Exp(rate 10) (reflected into [0, 20]). For the GA's scaled
// encoding p_r, omega, lambda_id and lambda_pd have knees (ga::GeneSpec).
const ga::GenomeSpec& cpfa_genome_spec();

// A genome (one value per gene, spec order) as CPFA parameters.
sim::CpfaParameters cpfa_from_genome(const Eigen::Ref<const Eigen::VectorXd>& genome);
Eigen::VectorXd genome_from_cpfa(const sim::CpfaParameters& parameters);

class CpfaProblem : public ga::Problem {
 public:
  // `runner` is not owned and must outlive the problem.
  CpfaProblem(sim::Scenario scenario, sim::Distribution distribution, TrialRunner& runner);

  const ga::GenomeSpec& spec() const override { return cpfa_genome_spec(); }

  // Every (genome, seed) pair goes to the runner as ONE batch (genome-major
  // order), so all workers stay busy across genome boundaries. Each score
  // depends only on (scenario, distribution, genome, seed): the same at any
  // thread count and at any row position.
  void evaluate(const Eigen::MatrixXd& genomes, std::span<const std::uint64_t> trial_seeds,
                Eigen::MatrixXd& trial_scores) override;

  std::string name() const override;

  // Called once per finished trial, from any worker thread (progress bars).
  void set_on_trial_done(std::function<void()> on_trial_done) { on_trial_done_ = std::move(on_trial_done); }

  // Wall seconds spent inside the runner (simulation and its scheduling),
  // summed over every evaluate() call: the GA benchmark's "simulation time".
  double simulation_seconds() const { return simulation_seconds_; }
  std::int64_t trials_run() const { return trials_run_; }

  const sim::Scenario& scenario() const { return scenario_; }
  sim::Distribution distribution() const { return distribution_; }

 private:
  sim::Scenario scenario_;
  sim::Distribution distribution_;
  TrialRunner& runner_;
  std::function<void()> on_trial_done_;
  double simulation_seconds_ = 0.0;
  std::int64_t trials_run_ = 0;
  // Scratch, reused between generations.
  std::vector<sim::Strategy> strategies_;
  std::vector<TrialTask> tasks_;
};

}  // namespace forage::evaluators
