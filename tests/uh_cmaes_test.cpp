// UH-CMA-ES (ga/uh_cmaes.hpp): the rank-change noise measure, convergence on
// a sphere, evaluations that fall without noise and rise with it, and a
// bit-for-bit resume through the checkpoint.
#include <gtest/gtest.h>

#include "optimisers/test_problems.hpp"
#include "ga/checkpoint.hpp"
#include "ga/uh_cmaes.hpp"

namespace forage::ga {
namespace {

using evaluators::NoisyProblem;
using evaluators::SphereProblem;
using evaluators::TestProblemSettings;

GaSettings cma_settings(int generations, std::uint64_t seed) {
  GaSettings settings;
  settings.population = 12;
  settings.generations = generations;
  settings.trials = 2;
  settings.seed = seed;
  return settings;
}

TEST(UhCmaes, NoiseMeasureIsNegativeForAStableRankingAndPositiveForAShuffledOne) {
  const std::vector<double> first{10, 9, 8, 7, 6, 5, 4, 3, 2, 1};
  EXPECT_LT(uh_cmaes_noise_measure(first, {10, 9}), 0.0);  // the same values again
  EXPECT_LT(uh_cmaes_noise_measure(first, {9.9, 8.9}), 0.0);
  EXPECT_GT(uh_cmaes_noise_measure(first, {0.5, 0.4}), 0.0);  // the best two now the worst
}

TEST(UhCmaes, SolvesTheSphereAndDropsToOneTrialWithoutNoise) {
  TestProblemSettings problem_settings;
  problem_settings.optimum = 1.5;
  SphereProblem sphere(problem_settings);
  GaState state = GaState::start(cma_settings(80, 3));
  run_uh_cmaes(sphere, state);
  EXPECT_GE(state.best_fitness, -1e-3);
  EXPECT_EQ(uh_cmaes_evaluations_per_candidate(state), 1.0);
  EXPECT_EQ(state.trial_seeds.size(), 1u);
}

TEST(UhCmaes, RaisesTheEvaluationsWhenNoiseDecidesTheRanking) {
  TestProblemSettings problem_settings;
  problem_settings.low = -0.1;  // every genome near the optimum: the noise dwarfs the differences
  problem_settings.high = 0.1;
  SphereProblem sphere(problem_settings);
  NoisyProblem noisy(sphere, 10.0);
  GaState state = GaState::start(cma_settings(8, 4));
  run_uh_cmaes(noisy, state);
  EXPECT_GT(uh_cmaes_evaluations_per_candidate(state), 2.0 * state.settings.trials);
  EXPECT_GT(state.trial_seeds.size(), 2u);
  EXPECT_GT(state.evaluations, 8 * 14 * 2);  // more than 8 generations of (12 + 2 re-evaluated) x 2
}

TEST(UhCmaes, ResumesBitForBitFromACheckpoint) {
  SphereProblem sphere;
  NoisyProblem noisy(sphere, 2.0);
  GaState straight = GaState::start(cma_settings(8, 9));
  run_uh_cmaes(noisy, straight);
  GaState first = GaState::start(cma_settings(8, 9));
  run_uh_cmaes(noisy, first, [](const GaState& state) { return state.generation < 4; });
  ASSERT_EQ(first.generation, 4);
  GaState resumed = parse_state(serialise_state(first), "memory");
  run_uh_cmaes(noisy, resumed);
  EXPECT_EQ(straight.population.genomes, resumed.population.genomes);
  EXPECT_EQ(straight.population.fitness, resumed.population.fitness);
  EXPECT_EQ(straight.optimizer_state, resumed.optimizer_state);
  EXPECT_EQ(straight.random.state(), resumed.random.state());
  EXPECT_EQ(straight.best_genome, resumed.best_genome);
  EXPECT_EQ(straight.evaluations, resumed.evaluations);
  ASSERT_EQ(straight.history.size(), resumed.history.size());
  for (std::size_t g = 0; g < straight.history.size(); ++g) EXPECT_EQ(straight.history[g].best, resumed.history[g].best);
}

TEST(UhCmaes, RefusesAnotherOptimizersState) {
  SphereProblem sphere;
  GaState state = GaState::start(cma_settings(2, 1));
  state.optimizer_state = "pagmo bytes";
  EXPECT_THROW(run_uh_cmaes(sphere, state), ProblemError);
}

}  // namespace
}  // namespace forage::ga
