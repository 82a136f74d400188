// The CPFA as a GA problem: the genome of docs/model.md, scores independent of thread count
// and batch position, and a GA that improves on the reduced scenario.
#include <algorithm>
#include <numbers>

#include <gtest/gtest.h>

#include "evaluators/backend.hpp"
#include "evaluators/cpfa_problem.hpp"
#include "evaluators/strategy_evaluation.hpp"
#include "ga/algorithm.hpp"
#include "sim/strategy.hpp"

namespace forage::evaluators {
namespace {

// Small enough for tests (a trial is a few milliseconds), long enough that a
// good CPFA delivers ~20 resources and a random genome far fewer.
sim::Scenario reduced_scenario() {
  sim::Scenario scenario = sim::default_scenario();
  scenario.duration = 300.0;
  scenario.robots = 6;
  scenario.resources = 200;
  scenario.arena_size = 10.0;
  return scenario;
}

Eigen::MatrixXd random_genomes(int count, std::uint64_t seed) {
  const ga::GenomeSpec& spec = cpfa_genome_spec();
  Random random(seed);
  Eigen::MatrixXd genomes(count, spec.size());
  Eigen::VectorXd genome(spec.size());
  for (int i = 0; i < count; ++i) {
    spec.draw(random, genome);
    genomes.row(i) = genome.transpose();
  }
  return genomes;
}

TEST(CpfaProblem, GenomeIsTheSevenSpecParameters) {
  const ga::GenomeSpec& spec = cpfa_genome_spec();
  const auto& info = sim::cpfa_parameter_info();
  ASSERT_EQ(spec.size(), 7);
  for (std::size_t g = 0; g < info.size(); ++g) {
    const auto& gene = spec.gene(static_cast<Eigen::Index>(g));
    EXPECT_EQ(gene.name, info[g].symbol);
    EXPECT_EQ(gene.low, info[g].low);
    EXPECT_EQ(gene.high, info[g].high);
  }
  EXPECT_EQ(spec.gene(2).high, 4 * std::numbers::pi);
  EXPECT_EQ(spec.gene(0).draw, ga::InitialDraw::uniform);
  EXPECT_EQ(spec.gene(3).draw, ga::InitialDraw::exponential);
  EXPECT_EQ(spec.gene(3).rate, 5.0);
  EXPECT_EQ(spec.gene(6).draw, ga::InitialDraw::exponential);
  EXPECT_EQ(spec.gene(6).rate, 10.0);
  // Exp(5) has mean 0.2: the drawn lambda_id values say so.
  const Eigen::MatrixXd genomes = random_genomes(2000, 5);
  EXPECT_NEAR(genomes.col(3).mean(), 0.2, 0.03);
  EXPECT_NEAR(genomes.col(6).mean(), 0.1, 0.015);
  EXPECT_NEAR(genomes.col(4).mean(), 10.0, 0.6);
}

TEST(CpfaProblem, GenomeRoundTripsThroughParameters) {
  const Eigen::MatrixXd genomes = random_genomes(3, 9);
  for (Eigen::Index i = 0; i < genomes.rows(); ++i) {
    const Eigen::VectorXd genome = genomes.row(i).transpose();
    EXPECT_EQ(genome_from_cpfa(cpfa_from_genome(genome)), genome);
  }
}

TEST(CpfaProblem, OneAndTwoThreadsGiveIdenticalScores) {
  const Eigen::MatrixXd genomes = random_genomes(10, 3);
  const std::vector<std::uint64_t> seeds = trial_seeds(42, 3);
  Eigen::MatrixXd scores[2];
  for (int threads = 1; threads <= 2; ++threads) {
    const auto runner = make_trial_runner(threads);
    CpfaProblem problem(reduced_scenario(), sim::Distribution::clustered, *runner);
    ga::evaluate_checked(problem, genomes, seeds, scores[threads - 1]);
  }
  EXPECT_EQ(scores[0], scores[1]);
  EXPECT_GT(scores[0].maxCoeff(), 0.0);  // not trivially equal: something was delivered
}

TEST(CpfaProblem, ScoreDependsOnlyOnGenomeAndSeed) {
  const Eigen::MatrixXd genomes = random_genomes(6, 4);
  const std::vector<std::uint64_t> seeds = trial_seeds(7, 2);
  const auto runner = make_trial_runner(2);
  CpfaProblem problem(reduced_scenario(), sim::Distribution::uniform, *runner);
  Eigen::MatrixXd scores, reversed_scores;
  ga::evaluate_checked(problem, genomes, seeds, scores);
  const Eigen::MatrixXd reversed = genomes.colwise().reverse();
  ga::evaluate_checked(problem, reversed, seeds, reversed_scores);
  EXPECT_EQ(scores, reversed_scores.colwise().reverse().eval());
  // And equals a plain run_trial of the same parameters.
  const sim::Strategy strategy = cpfa_from_genome(genomes.row(2).transpose());
  EXPECT_EQ(scores(2, 1), sim::run_trial(reduced_scenario(), strategy, sim::Distribution::uniform, seeds[1])
                              .resources_delivered);
  EXPECT_EQ(problem.trials_run(), 24);
}

// On the reduced uniform scenario (300 s, 6 robots, 200 resources, 10 m: the
// least noisy distribution; a random genome delivers 1-2 resources, a good
// CPFA about 20) the GA improves within 10 generations of 12 genomes x 3
// trials. Single in-run scores are noisy (3 trials), so the test checks two
// things that held for every GA seed from 1 to 12 when it was written (this
// one fixed, so the test is deterministic): the best-so-far after the last
// generation is above generation 0's best, and the population's mean fitness
// of the last generation is at least 1.5 times that of the first (observed
// ratios 1.7 to 6.6).
TEST(CpfaProblem, GaImprovesFitnessOverTenGenerations) {
  const auto runner = make_trial_runner(2);
  CpfaProblem problem(reduced_scenario(), sim::Distribution::uniform, *runner);
  ga::GaSettings settings = ga::GaSettings::classic({});  // the GA these observations were made with
  settings.population = 12;
  settings.generations = 10;
  settings.trials = 3;
  settings.seed = 2024;
  ga::GeneticAlgorithm algorithm(ga::GaState::start(settings));
  algorithm.run(problem);
  const ga::GaState& state = algorithm.state();
  ASSERT_EQ(state.history.size(), 10u);
  const ga::HistoryRow& first = state.history.front();
  const ga::HistoryRow& last = state.history.back();
  EXPECT_GT(state.best_fitness, first.best);
  EXPECT_GT(state.best_generation, 0);
  EXPECT_GT(last.mean, 1.5 * first.mean) << "first mean " << first.mean << ", last mean " << last.mean;
}

}  // namespace
}  // namespace forage::evaluators
