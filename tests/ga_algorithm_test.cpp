// The GA end to end on analytic problems: it solves them within a stated
// budget, it is deterministic, elites survive, and each stop criterion works.
#include <cmath>

#include <gtest/gtest.h>

#include "optimisers/test_problems.hpp"
#include "ga/algorithm.hpp"

namespace forage::ga {
namespace {

using evaluators::NoisyProblem;
using evaluators::RastriginProblem;
using evaluators::SphereProblem;
using evaluators::TestProblemSettings;

// Everything but the wall-clock columns, bit for bit.
void expect_same_history(const std::vector<HistoryRow>& a, const std::vector<HistoryRow>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].generation, b[i].generation);
    EXPECT_EQ(a[i].best, b[i].best) << "generation " << i;
    EXPECT_EQ(a[i].mean, b[i].mean) << "generation " << i;
    EXPECT_EQ(a[i].sd, b[i].sd) << "generation " << i;
    EXPECT_EQ(a[i].diversity, b[i].diversity) << "generation " << i;
    EXPECT_EQ(a[i].evaluations, b[i].evaluations);
    EXPECT_EQ(a[i].best_genome, b[i].best_genome) << "generation " << i;
  }
}

GaSettings small_settings(int population, int generations, std::uint64_t seed) {
  GaSettings settings;
  settings.population = population;
  settings.generations = generations;
  settings.trials = 1;  // deterministic problems: one trial is enough
  settings.seed = seed;
  // The classic GA these budgets were measured with; the search options have
  // their own tests (ga_variants_test.cpp).
  return GaSettings::classic(settings);
}

// Budget: population 100 x 150 generations x 1 trial = 15,000 evaluations,
// default operators (uniform crossover, mutation 0.1 / sigma 5% of range, 1 elite).
// Tolerance: squared distance to the optimum <= 0.005 (fitness >= -0.005), on
// each of 3 seeds (seeds 1-10 all reach <= 0.0011). Shifted optimum (1.5 on [-5.12, 5.12]) so the centre is no help.
TEST(GaAlgorithm, Solves7DSphereTo5eMinus3Within15000Evaluations) {
  TestProblemSettings problem_settings;
  problem_settings.optimum = 1.5;
  SphereProblem sphere(problem_settings);
  for (const std::uint64_t seed : {1ULL, 2ULL, 3ULL}) {
    GeneticAlgorithm ga(GaState::start(small_settings(100, 150, seed)));
    EXPECT_EQ(ga.run(sphere), StopReason::generations);
    EXPECT_EQ(ga.state().evaluations, 15000);
    EXPECT_GE(ga.state().best_fitness, -0.005) << "seed " << seed;
    EXPECT_DOUBLE_EQ(sphere.value(ga.state().best_genome), ga.state().best_fitness);
  }
}

// Budget: population 100 x 200 generations x 1 trial = 20,000 evaluations,
// default operators. Tolerance: Rastrigin value <= 0.5 (fitness >= -0.5):
// every coordinate in the global optimum's basin (a neighbouring basin costs
// about 1); on each of 3 seeds (seeds 1-10 all reach <= 0.12).
TEST(GaAlgorithm, Solves7DRastriginToHalfWithin20000Evaluations) {
  RastriginProblem rastrigin;
  for (const std::uint64_t seed : {1ULL, 2ULL, 3ULL}) {
    GeneticAlgorithm ga(GaState::start(small_settings(100, 200, seed)));
    ga.run(rastrigin);
    EXPECT_GE(ga.state().best_fitness, -0.5) << "seed " << seed;
  }
}

TEST(GaAlgorithm, EveryCrossoverImprovesOnRandomSearch) {
  SphereProblem sphere;
  for (const Crossover kind : {Crossover::uniform, Crossover::blx_alpha, Crossover::sbx}) {
    GaSettings settings = small_settings(40, 60, 4);
    settings.crossover = kind;
    GeneticAlgorithm ga(GaState::start(settings));
    ga.run(sphere);
    // A random point scores about -7 * 8.7 = -61; 2,400 evaluations of random search reach about -10.
    EXPECT_GE(ga.state().best_fitness, -0.5) << to_string(kind);
    EXPECT_GT(ga.state().history.back().mean, ga.state().history.front().mean) << to_string(kind);
  }
}

TEST(GaAlgorithm, SameSeedGivesIdenticalRunsDifferentSeedDoesNot) {
  RastriginProblem rastrigin;
  GaSettings settings = small_settings(30, 12, 42);
  settings.trials = 3;
  GeneticAlgorithm first(GaState::start(settings));
  GeneticAlgorithm second(GaState::start(settings));
  first.run(rastrigin);
  second.run(rastrigin);
  expect_same_history(first.state().history, second.state().history);
  EXPECT_EQ(first.state().population.genomes, second.state().population.genomes);
  EXPECT_EQ(first.state().trial_seeds, second.state().trial_seeds);
  EXPECT_EQ(first.state().random.state(), second.state().random.state());

  settings.seed = 43;
  GeneticAlgorithm other(GaState::start(settings));
  other.run(rastrigin);
  EXPECT_NE(other.state().history.back().best_genome, first.state().history.back().best_genome);
}

// Records the seeds it is given, to check common random numbers.
class SeedRecorder : public Problem {
 public:
  SeedRecorder() : spec_({{"x", 0.0, 1.0}, {"y", 0.0, 1.0}}) {}
  const GenomeSpec& spec() const override { return spec_; }
  void evaluate(const Eigen::MatrixXd& genomes, std::span<const std::uint64_t> seeds,
                Eigen::MatrixXd& scores) override {
    seen.emplace_back(seeds.begin(), seeds.end());
    for (Eigen::Index i = 0; i < genomes.rows(); ++i)
      for (Eigen::Index t = 0; t < scores.cols(); ++t)
        scores(i, t) = genomes(i, 0) + static_cast<double>(seeds[static_cast<std::size_t>(t)] % 7);
  }
  std::vector<std::vector<std::uint64_t>> seen;

 private:
  GenomeSpec spec_;
};

TEST(GaAlgorithm, FreshTrialSeedsEveryGenerationSharedByTheWholePopulation) {
  SeedRecorder problem;
  GaSettings settings = small_settings(10, 4, 8);
  settings.trials = 5;
  GeneticAlgorithm ga(GaState::start(settings));
  ga.run(problem);
  ASSERT_EQ(problem.seen.size(), 4u);  // one batch per generation: every genome on the same seeds
  for (const auto& seeds : problem.seen) EXPECT_EQ(seeds.size(), 5u);
  for (std::size_t g = 1; g < problem.seen.size(); ++g) EXPECT_NE(problem.seen[g], problem.seen[g - 1]);
  EXPECT_EQ(ga.state().trial_seeds, problem.seen.back());
  EXPECT_EQ(ga.state().population.trial_scores.rows(), 10);
  EXPECT_EQ(ga.state().population.trial_scores.cols(), 5);  // every trial score kept
}

TEST(GaAlgorithm, ElitesAreCarriedUnchangedAndReEvaluated) {
  TestProblemSettings problem_settings;
  SphereProblem sphere(problem_settings);
  NoisyProblem noisy(sphere, 5.0);  // noise large against the differences late in the run
  GaSettings settings = small_settings(20, 1, 6);
  settings.elites = 3;
  settings.trials = 2;
  GeneticAlgorithm ga(GaState::start(settings));
  for (int generation = 0; generation < 10; ++generation) {
    ga.set_generation_limit(generation + 1);
    const Population before = ga.state().population;
    ga.step(noisy);
    if (generation == 0) continue;
    std::vector<Eigen::Index> order;
    fittest_first(before.fitness, order);
    const Population& after = ga.state().population;
    for (int e = 0; e < 3; ++e) {
      // Elite e is row e, unchanged, with a fresh score on this generation's seeds.
      EXPECT_EQ(Genome(after.genomes.row(e)), Genome(before.genomes.row(order[static_cast<std::size_t>(e)])));
    }
    EXPECT_NE(after.fitness(0), before.fitness(order[0])) << "generation " << generation;
  }
}

TEST(GaAlgorithm, NoisyFitnessIsAFunctionOfGenomeAndSeedOnly) {
  SphereProblem sphere;
  NoisyProblem noisy(sphere, 1.0);
  Eigen::MatrixXd genomes(3, 7);
  genomes.setZero();
  genomes(1, 0) = 1.0;
  genomes.row(2) = genomes.row(0);
  const std::vector<std::uint64_t> seeds{10, 20};
  Eigen::MatrixXd scores;
  evaluate_checked(noisy, genomes, seeds, scores);
  EXPECT_EQ(scores.row(0), scores.row(2));  // same genome, same seed: same score wherever it sits
  EXPECT_NE(scores(0, 0), scores(0, 1));
  // Rows in the other order: each genome keeps its scores.
  const Eigen::MatrixXd reversed = genomes.colwise().reverse();
  Eigen::MatrixXd reversed_scores;
  evaluate_checked(noisy, reversed, seeds, reversed_scores);
  EXPECT_EQ(reversed_scores.row(1), scores.row(1));
  EXPECT_EQ(reversed_scores.row(0), scores.row(2));
}

TEST(GaAlgorithm, NoisySphereStillConverges) {
  SphereProblem sphere;
  NoisyProblem noisy(sphere, 2.0);
  GaSettings settings = small_settings(60, 60, 12);
  settings.trials = 8;
  GeneticAlgorithm ga(GaState::start(settings));
  ga.run(noisy);
  // Judge the final generation's best genome on the noise-free function.
  EXPECT_GE(sphere.value(ga.state().history.back().best_genome), -1.0);
}

TEST(GaAlgorithm, StopsAtTargetFitness) {
  SphereProblem sphere;
  GaSettings settings = small_settings(50, 1000, 2);
  settings.target_fitness = -1.0;
  GeneticAlgorithm ga(GaState::start(settings));
  EXPECT_EQ(ga.run(sphere), StopReason::target_fitness);
  EXPECT_GE(ga.state().best_fitness, -1.0);
  EXPECT_LT(ga.state().generation, 1000);
  // It stopped at the first generation that reached the target.
  for (std::size_t i = 0; i + 1 < ga.state().history.size(); ++i) EXPECT_LT(ga.state().history[i].best, -1.0);
}

// A flat problem never improves after generation 0.
class FlatProblem : public Problem {
 public:
  FlatProblem() : spec_({{"x", 0.0, 1.0}}) {}
  const GenomeSpec& spec() const override { return spec_; }
  void evaluate(const Eigen::MatrixXd&, std::span<const std::uint64_t>, Eigen::MatrixXd& scores) override {
    scores.setConstant(1.0);
  }

 private:
  GenomeSpec spec_;
};

TEST(GaAlgorithm, StopsAfterStallGenerationsWithoutImprovement) {
  FlatProblem flat;
  GaSettings settings = small_settings(10, 1000, 3);
  settings.stall_generations = 5;
  GeneticAlgorithm ga(GaState::start(settings));
  EXPECT_EQ(ga.run(flat), StopReason::stalled);
  EXPECT_EQ(ga.state().best_generation, 0);
  EXPECT_EQ(ga.state().generation, 6);  // generation 0, then 5 without improvement
}

TEST(GaAlgorithm, StopsAtTheWallTimeLimitBetweenGenerations) {
  // A slow problem: each generation takes at least 20 ms.
  class SlowProblem : public FlatProblem {
   public:
    void evaluate(const Eigen::MatrixXd& g, std::span<const std::uint64_t> s, Eigen::MatrixXd& scores) override {
      const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(20);
      while (std::chrono::steady_clock::now() < until) {
      }
      FlatProblem::evaluate(g, s, scores);
    }
  } slow;
  GaSettings settings = small_settings(4, 1000, 3);
  settings.wall_time_limit = 0.1;
  GeneticAlgorithm ga(GaState::start(settings));
  EXPECT_EQ(ga.run(slow), StopReason::wall_time);
  EXPECT_GE(ga.state().generation, 3);
  EXPECT_LE(ga.state().generation, 10);
  EXPECT_GE(ga.state().wall_seconds, 0.1);
}

TEST(GaAlgorithm, CallbackCanStopTheRunAndSeesEveryGeneration) {
  SphereProblem sphere;
  GeneticAlgorithm ga(GaState::start(small_settings(10, 100, 1)));
  int calls = 0;
  EXPECT_EQ(ga.run(sphere, [&](const GaState& state) { return ++calls, state.generation < 4; }),
            StopReason::requested);
  EXPECT_EQ(calls, 4);
  EXPECT_EQ(ga.state().generation, 4);
}

TEST(GaAlgorithm, HistoryRowsDescribeTheirGeneration) {
  SphereProblem sphere;
  GaSettings settings = small_settings(25, 5, 9);
  settings.trials = 2;
  GeneticAlgorithm ga(GaState::start(settings));
  ga.run(sphere);
  const auto& history = ga.state().history;
  ASSERT_EQ(history.size(), 5u);
  const Population& last = ga.state().population;
  EXPECT_EQ(history.back().best, last.fitness.maxCoeff());
  EXPECT_DOUBLE_EQ(history.back().mean, last.fitness.mean());
  const double sd = std::sqrt((last.fitness.array() - last.fitness.mean()).square().sum() / 24.0);
  EXPECT_NEAR(history.back().sd, sd, 1e-9 * (1.0 + sd));
  EXPECT_EQ(history.back().evaluations, 5 * 25 * 2);
  EXPECT_GT(history.front().diversity, 0.2);  // uniform on the box: SD / range = 1 / sqrt(12) ~ 0.29
  EXPECT_LT(history.front().diversity, 0.4);
  for (std::size_t i = 1; i < history.size(); ++i) EXPECT_GE(history[i].wall_seconds, history[i - 1].wall_seconds);
  EXPECT_EQ(ga.state().best_fitness, [&] {
    double best = -1e300;
    for (const auto& row : history) best = std::max(best, row.best);
    return best;
  }());
}

TEST(GaAlgorithm, RefusesAProblemWithOtherGenes) {
  SphereProblem sphere;
  GeneticAlgorithm ga(GaState::start(small_settings(10, 5, 1)));
  ga.step(sphere);
  RastriginProblem other(TestProblemSettings{.dimension = 3});
  EXPECT_THROW(ga.step(other), ProblemError);
}

}  // namespace
}  // namespace forage::ga
