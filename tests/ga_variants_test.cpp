// The GA's search options: the scaled encoding (knees), self-adaptive
// mutation, accumulated elite scores with the champion as the result,
// immigrants, and random search. Each is checked for what it promises, and a
// run with all of them resumes bit for bit.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "core/input_error.hpp"
#include "evaluators/cpfa_problem.hpp"
#include "optimisers/test_problems.hpp"
#include "ga/algorithm.hpp"
#include "ga/checkpoint.hpp"

namespace forage::ga {
namespace {

using evaluators::NoisyProblem;
using evaluators::SphereProblem;
using evaluators::TestProblemSettings;

// The classic GA; each test switches on the option it checks.
GaSettings settings_of(int population, int generations, int trials, std::uint64_t seed) {
  GaSettings settings = GaSettings::classic({});
  settings.population = population;
  settings.generations = generations;
  settings.trials = trials;
  settings.seed = seed;
  return settings;
}

TEST(GaVariants, UnitCoordinatesAreMonotoneAndRoundTrip) {
  const GenomeSpec spec({{"linear", -2.0, 6.0}, {"knee", 0.0, 20.0, InitialDraw::uniform, 1.0, 0.01}});
  EXPECT_EQ(spec.to_unit(0, -2.0), 0.0);
  EXPECT_EQ(spec.to_unit(0, 6.0), 1.0);
  EXPECT_DOUBLE_EQ(spec.to_unit(0, 0.0), 0.25);
  EXPECT_EQ(spec.to_unit(1, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(spec.to_unit(1, 20.0), 1.0);
  // The knee itself sits at log 2 / log(1 + range / knee): far from 0.01 / 20 of the range.
  EXPECT_NEAR(spec.to_unit(1, 0.01), std::log(2.0) / std::log1p(2000.0), 1e-12);
  double previous = -1.0;
  for (double x = 0.0; x <= 20.0; x += 0.37) {
    const double unit = spec.to_unit(1, x);
    EXPECT_GT(unit, previous);
    previous = unit;
    EXPECT_NEAR(spec.from_unit(1, unit), x, 1e-12 * (1.0 + x));
  }
  EXPECT_THROW(GenomeSpec({{"bad", 0.0, 1.0, InitialDraw::uniform, 1.0, -1.0}}), std::invalid_argument);
}

TEST(GaVariants, ScaledInitialDrawCoversWhereForagersForage) {
  // A robot that gives up with p_r >= 0.01 per search step rarely delivers;
  // the natural draw puts 1% of genomes below that, the scaled one about a third.
  const GenomeSpec& spec = evaluators::cpfa_genome_spec();
  const Eigen::Index p_r = 1;
  ASSERT_EQ(spec.gene(p_r).name, "p_r");
  for (const Encoding encoding : {Encoding::natural, Encoding::scaled}) {
    Random random(5);
    Genome genome(spec.size());
    int below = 0;
    const int draws = 4000;
    for (int i = 0; i < draws; ++i) {
      draw_initial(spec, encoding, random, genome);
      ASSERT_TRUE(spec.contains(genome));
      below += genome(p_r) < 0.01 ? 1 : 0;
    }
    const double share = static_cast<double>(below) / draws;
    const double expected = encoding == Encoding::natural ? 0.01 : std::log(11.0) / std::log(1001.0);
    EXPECT_NEAR(share, expected, 0.03) << static_cast<int>(encoding);
  }
}

TEST(GaVariants, SelfAdaptiveStepSizesShrinkOnASphereAndStayInBounds) {
  TestProblemSettings shifted;
  shifted.optimum = 1.5;
  SphereProblem sphere(shifted);
  GaSettings settings = settings_of(30, 80, 1, 3);
  settings.mutation = Mutation::self_adaptive;
  settings.mutation_rate = 1.0;
  settings.mutation_sigma = 0.1;
  GeneticAlgorithm adaptive(GaState::start(settings));
  adaptive.run(sphere);
  const Eigen::VectorXd& steps = adaptive.state().population.step_sizes;
  ASSERT_EQ(steps.size(), 30);
  EXPECT_GE(steps.minCoeff(), 1e-3);
  EXPECT_LE(steps.maxCoeff(), 0.5);
  std::vector<double> sorted(steps.data(), steps.data() + steps.size());
  std::sort(sorted.begin(), sorted.end());
  EXPECT_LT(sorted[15], 0.05);  // near the optimum, small steps win

  settings.mutation = Mutation::fixed;
  GeneticAlgorithm fixed(GaState::start(settings));
  fixed.run(sphere);
  EXPECT_TRUE((fixed.state().population.step_sizes.array() == 0.1).all());
  // Steps that shrink get closer than a fixed 10% of the range.
  EXPECT_GT(adaptive.state().best_fitness, fixed.state().best_fitness);
}

// Keeps every generation's seeds, to recompute accumulated means.
struct SeedLog {
  std::vector<std::vector<std::uint64_t>> seeds;
};

TEST(GaVariants, AccumulatedEliteFitnessIsTheMeanOfAllItsTrials) {
  SphereProblem sphere;
  NoisyProblem noisy(sphere, 3.0);
  GaSettings settings = settings_of(10, 8, 2, 9);
  settings.elites = 3;
  settings.elite_scores = EliteScores::accumulate;
  GeneticAlgorithm ga(GaState::start(settings));
  SeedLog log;
  ga.run(noisy, [&](const GaState& state) {
    log.seeds.push_back(state.trial_seeds);
    return true;
  });
  const GaState& state = ga.state();
  const Population& population = state.population;
  int accumulated = 0;
  for (Eigen::Index i = 0; i < population.size(); ++i) {
    const auto generations_scored = static_cast<std::size_t>(population.trial_counts(i) / settings.trials);
    ASSERT_GE(generations_scored, 1u);
    if (generations_scored > 1) {
      ++accumulated;
      EXPECT_LT(i, settings.elites) << "only elites carry earlier trials";
    }
    // The mean over this genome's scores on every generation it was in.
    double sum = 0.0;
    Eigen::MatrixXd genome = population.genomes.row(i);
    for (std::size_t g = log.seeds.size() - generations_scored; g < log.seeds.size(); ++g) {
      Eigen::MatrixXd scores;
      evaluate_checked(noisy, genome, log.seeds[g], scores);
      sum += scores.sum();
    }
    EXPECT_NEAR(population.fitness(i), sum / population.trial_counts(i), 1e-9) << "individual " << i;
  }
  EXPECT_GT(accumulated, 0);
  // The result is the champion: the fittest individual scored more than once.
  Eigen::Index champion = -1;
  for (Eigen::Index i = 0; i < population.size(); ++i)
    if (population.trial_counts(i) > settings.trials && (champion < 0 || population.fitness(i) > population.fitness(champion)))
      champion = i;
  ASSERT_GE(champion, 0);
  EXPECT_EQ(state.best_genome, Genome(population.genomes.row(champion).transpose()));
  EXPECT_EQ(state.best_fitness, population.fitness(champion));
}

TEST(GaVariants, ReplacedEliteScoresKeepTheHighestEverSeen) {
  SphereProblem sphere;
  NoisyProblem noisy(sphere, 3.0);
  GaSettings settings = settings_of(10, 8, 2, 9);
  settings.elites = 3;
  GeneticAlgorithm ga(GaState::start(settings));
  ga.run(noisy);
  double highest = -1e300;
  for (const auto& row : ga.state().history) highest = std::max(highest, row.best);
  EXPECT_EQ(ga.state().best_fitness, highest);
  EXPECT_TRUE((ga.state().population.trial_counts.array() == 2.0).all());
}

TEST(GaVariants, ImmigrantsAreFreshDrawsAtTheEndOfEachGeneration) {
  TestProblemSettings shifted;
  shifted.optimum = 1.5;
  SphereProblem sphere(shifted);
  GaSettings settings = settings_of(20, 40, 1, 2);
  settings.immigrants = 0.25;
  ASSERT_EQ(immigrant_count(settings), 5);
  GeneticAlgorithm ga(GaState::start(settings));
  ga.run(sphere);
  const Population& population = ga.state().population;
  const Genome optimum = Genome::Constant(7, 1.5);
  double bred = 0.0, immigrant = 0.0;
  for (Eigen::Index i = 0; i < 15; ++i) bred += (population.genomes.row(i).transpose() - optimum).norm() / 15;
  for (Eigen::Index i = 15; i < 20; ++i) immigrant += (population.genomes.row(i).transpose() - optimum).norm() / 5;
  // Bred rows gather round the optimum (1.7 from it on this seed); fresh uniform draws in
  // [-5.12, 5.12]^7 lie about 8 from it on average.
  EXPECT_LT(bred, 0.5 * immigrant);
  EXPECT_GT(immigrant, 3.0);
}

TEST(GaVariants, ElitesAndImmigrantsMustLeaveRoomForChildren) {
  Overrides overrides({"population=10", "elites=5", "immigrants=0.5"});
  EXPECT_THROW(load_default_ga_settings(&overrides), InputError);
  Overrides fine({"population=10", "elites=4", "immigrants=0.5", "encoding=scaled", "mutation=self_adaptive",
                  "elite_scores=accumulate"});
  const GaSettings settings = load_default_ga_settings(&fine);
  EXPECT_EQ(settings.encoding, Encoding::scaled);
  EXPECT_EQ(settings.mutation, Mutation::self_adaptive);
  EXPECT_EQ(settings.elite_scores, EliteScores::accumulate);
  EXPECT_EQ(load_ga_settings_text(canonical_settings_text(settings), "canonical"), settings);
  Overrides misspelt({"mutation=adaptive"});
  EXPECT_THROW(load_default_ga_settings(&misspelt), InputError);
}

GaSettings every_option() {
  GaSettings settings = settings_of(12, 6, 3, 21);
  settings.encoding = Encoding::scaled;
  settings.mutation = Mutation::self_adaptive;
  settings.elite_scores = EliteScores::accumulate;
  settings.elites = 3;
  settings.immigrants = 0.2;
  settings.crossover = Crossover::sbx;
  return settings;
}

TEST(GaVariants, EveryOptionResumesBitForBit) {
  SphereProblem sphere;
  NoisyProblem noisy(sphere, 2.0);
  GeneticAlgorithm straight(GaState::start(every_option()));
  straight.run(noisy);
  GeneticAlgorithm first(GaState::start(every_option()));
  first.run(noisy, [](const GaState& state) { return state.generation < 3; });
  GeneticAlgorithm resumed(parse_state(serialise_state(first.state()), "memory"));
  resumed.run(noisy);
  const GaState& a = straight.state();
  const GaState& b = resumed.state();
  EXPECT_EQ(a.population.genomes, b.population.genomes);
  EXPECT_EQ(a.population.fitness, b.population.fitness);
  EXPECT_EQ(a.population.step_sizes, b.population.step_sizes);
  EXPECT_EQ(a.population.trial_counts, b.population.trial_counts);
  EXPECT_EQ(a.random.state(), b.random.state());
  EXPECT_EQ(a.best_genome, b.best_genome);
  EXPECT_EQ(a.best_fitness, b.best_fitness);
  EXPECT_EQ(a.best_generation, b.best_generation);
}

TEST(GaVariants, RandomSearchDrawsFreshGenomesAndKeepsTheBest) {
  TestProblemSettings shifted;
  shifted.optimum = 1.5;
  SphereProblem sphere(shifted);
  GaSettings settings = settings_of(10, 5, 2, 4);
  RandomSearch search(GaState::start(settings));
  EXPECT_EQ(search.run(sphere), StopReason::generations);
  const GaState& state = search.state();
  EXPECT_EQ(state.evaluations, 10 * 5 * 2);
  ASSERT_EQ(state.history.size(), 5u);
  double highest = -1e300;
  for (const auto& row : state.history) highest = std::max(highest, row.best);
  EXPECT_EQ(state.best_fitness, highest);
  // The same seed gives the same search; resumed half-way, too.
  RandomSearch first(GaState::start(settings));
  first.run(sphere, [](const GaState& s) { return s.generation < 2; });
  RandomSearch resumed(parse_state(serialise_state(first.state()), "memory"));
  resumed.run(sphere);
  EXPECT_EQ(resumed.state().best_genome, state.best_genome);
  EXPECT_EQ(resumed.state().random.state(), state.random.state());
  // And the GA beats it at the same budget on a smooth problem.
  GeneticAlgorithm ga(GaState::start(settings));
  ga.run(sphere);
  RandomSearch long_search(GaState::start(settings_of(10, 40, 1, 4)));
  long_search.run(sphere);
  GeneticAlgorithm long_ga(GaState::start(settings_of(10, 40, 1, 4)));
  long_ga.run(sphere);
  EXPECT_GT(long_ga.state().best_fitness, long_search.state().best_fitness);
}

}  // namespace
}  // namespace forage::ga
