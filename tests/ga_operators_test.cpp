// GA operators: selection pressure, crossover, mutation, reflection, initial
// draws, and the central evaluation checks.
#include <cmath>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/random.hpp"
#include "ga/genome.hpp"
#include "ga/operators.hpp"
#include "ga/problem.hpp"

namespace forage::ga {
namespace {

GenomeSpec unit_spec(int genes, double low = 0.0, double high = 1.0) {
  std::vector<GeneSpec> list;
  for (int i = 0; i < genes; ++i) list.push_back({fmt::format("g{}", i), low, high});
  return GenomeSpec(list);
}

// |observed - expected| within `sigmas` binomial standard deviations.
void expect_frequency(int hits, int draws, double probability, double sigmas = 5.0) {
  const double expected = draws * probability;
  const double sd = std::sqrt(draws * probability * (1.0 - probability));
  EXPECT_NEAR(hits, expected, sigmas * sd) << "probability " << probability;
}

TEST(GaOperators, TournamentOfTwoPicksTheBetterOfTwoThreeQuartersOfTheTime) {
  // Drawn with replacement: the better of two wins unless both draws are the worse one.
  Eigen::VectorXd fitness(2);
  fitness << 1.0, 5.0;
  Random random(11);
  const int draws = 100000;
  int better = 0;
  for (int i = 0; i < draws; ++i) better += tournament_select(fitness, 2, random) == 1 ? 1 : 0;
  expect_frequency(better, draws, 0.75);
}

TEST(GaOperators, TournamentSelectionFrequencyByRankMatchesTheory) {
  const int n = 10;
  Eigen::VectorXd fitness(n);
  // Shuffled distinct fitnesses: index i has rank rank_of[i] (0 = best).
  const int rank_of[n] = {3, 7, 0, 9, 5, 1, 8, 2, 6, 4};
  for (int i = 0; i < n; ++i) fitness(i) = 100.0 - rank_of[i];
  Random random(5);
  std::vector<int> picks(n, 0);
  const int draws = 200000;
  for (int i = 0; i < draws; ++i) ++picks[static_cast<std::size_t>(tournament_select(fitness, 2, random))];
  for (int i = 0; i < n; ++i) {
    const double probability = (2.0 * (n - rank_of[i]) - 1.0) / (n * n);
    expect_frequency(picks[static_cast<std::size_t>(i)], draws, probability);
  }
}

TEST(GaOperators, LargerTournamentsSelectHarder) {
  Eigen::VectorXd fitness = Eigen::VectorXd::LinSpaced(20, 0.0, 19.0);
  Random random(3);
  double mean_k1 = 0.0, mean_k4 = 0.0;
  for (int i = 0; i < 20000; ++i) {
    mean_k1 += fitness(tournament_select(fitness, 1, random));
    mean_k4 += fitness(tournament_select(fitness, 4, random));
  }
  EXPECT_NEAR(mean_k1 / 20000, 9.5, 0.2);  // size 1: no pressure
  EXPECT_GT(mean_k4 / 20000, 14.0);        // E[max of 4 of U{0..19}] ~ 15.1
}

TEST(GaOperators, FittestFirstIsStableOnTies) {
  Eigen::VectorXd fitness(5);
  fitness << 1.0, 3.0, 2.0, 3.0, 0.0;
  std::vector<Eigen::Index> order;
  fittest_first(fitness, order);
  EXPECT_EQ(order, (std::vector<Eigen::Index>{1, 3, 2, 0, 4}));
}

TEST(GaOperators, UniformCrossoverTakesEachGeneFromOneParentHalfTheTime) {
  const int genes = 50;
  const GenomeSpec spec = unit_spec(genes, -100.0, 100.0);
  Genome a(genes), b(genes), child(genes);
  for (int g = 0; g < genes; ++g) {
    a(g) = g;
    b(g) = -g - 0.5;
  }
  Random random(7);
  int from_a = 0, total = 0;
  for (int round = 0; round < 2000; ++round) {
    crossover({Crossover::uniform}, spec, a, b, child, random);
    for (int g = 0; g < genes; ++g) {
      ASSERT_TRUE(child(g) == a(g) || child(g) == b(g)) << "gene " << g << " = " << child(g);
      from_a += child(g) == a(g) ? 1 : 0;
      ++total;
    }
  }
  expect_frequency(from_a, total, 0.5);
}

TEST(GaOperators, BlxAlphaStaysInTheExtendedIntervalAndInBounds) {
  const GenomeSpec spec = unit_spec(2, 0.0, 1.0);
  Genome a(2), b(2), child(2);
  a << 0.4, 0.0;
  b << 0.6, 0.1;  // gene 1 sits on the bound: its extension is reflected
  Random random(9);
  double low = 1.0, high = 0.0;
  for (int round = 0; round < 20000; ++round) {
    crossover_blx(0.5, spec, a, b, child, random);
    ASSERT_TRUE(spec.contains(child));
    low = std::min(low, child(0));
    high = std::max(high, child(0));
  }
  // Gene 0: U[0.4 - 0.1, 0.6 + 0.1] = [0.3, 0.7], and it fills it.
  EXPECT_GE(low, 0.3);
  EXPECT_LE(high, 0.7);
  EXPECT_LT(low, 0.31);
  EXPECT_GT(high, 0.69);
}

TEST(GaOperators, SbxStaysInBoundsAndCentresOnTheParents) {
  const GenomeSpec spec = unit_spec(1, 0.0, 1.0);
  Genome a(1), b(1), child(1);
  a << 0.3;
  b << 0.5;
  Random random(13);
  int crossed = 0, near_parents = 0;
  const int rounds = 20000;
  for (int round = 0; round < rounds; ++round) {
    crossover_sbx(15.0, spec, a, b, child, random);
    ASSERT_TRUE(spec.contains(child));
    if (child(0) != a(0)) {
      ++crossed;
      // eta = 15 keeps children close to a parent.
      if (std::abs(child(0) - 0.3) < 0.1 || std::abs(child(0) - 0.5) < 0.1) ++near_parents;
    }
  }
  expect_frequency(crossed, rounds, 0.5);
  EXPECT_GT(near_parents, 0.9 * crossed);
}

TEST(GaOperators, MutationStaysInBoundsWithTheAskedForRate) {
  const int genes = 7;
  const GenomeSpec spec = unit_spec(genes, -2.0, 3.0);
  Random random(17);
  const int rounds = 20000;
  for (const double rate : {0.1, 0.5}) {
    int mutated = 0;
    for (int round = 0; round < rounds; ++round) {
      Genome genome(genes);
      // Start on and near the bounds, with a large sigma, to provoke reflection.
      for (int g = 0; g < genes; ++g) genome(g) = g % 2 ? -2.0 : 2.99;
      const Genome before = genome;
      const int count = mutate_gaussian(spec, rate, 0.5, genome, random);
      ASSERT_TRUE(spec.contains(genome));
      int changed = 0;
      for (int g = 0; g < genes; ++g) changed += genome(g) != before(g) ? 1 : 0;
      ASSERT_EQ(changed, count);  // a Gaussian step of 0 has probability 0
      mutated += count;
    }
    expect_frequency(mutated, rounds * genes, rate);
  }
}

TEST(GaOperators, MutationSigmaIsAFractionOfTheRange) {
  const GenomeSpec spec = unit_spec(1, 0.0, 100.0);
  Random random(19);
  double squares = 0.0;
  const int rounds = 20000;
  for (int round = 0; round < rounds; ++round) {
    Genome genome(1);
    genome << 50.0;
    mutate_gaussian(spec, 1.0, 0.05, genome, random);  // sigma = 5; 50 +- 5 never reaches the bounds in practice
    squares += (genome(0) - 50.0) * (genome(0) - 50.0);
  }
  EXPECT_NEAR(std::sqrt(squares / rounds), 5.0, 0.15);
}

TEST(GaOperators, ReflectionIntoBounds) {
  EXPECT_DOUBLE_EQ(reflect_into_bounds(0.5, 0.0, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(reflect_into_bounds(1.2, 0.0, 1.0), 0.8);
  EXPECT_DOUBLE_EQ(reflect_into_bounds(-0.3, 0.0, 1.0), 0.3);
  EXPECT_DOUBLE_EQ(reflect_into_bounds(2.5, 0.0, 1.0), 0.5);   // up, back down, past 0 ... lands at 0.5
  EXPECT_DOUBLE_EQ(reflect_into_bounds(-1.5, 0.0, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(reflect_into_bounds(3.25, 1.0, 2.0), 1.25);  // 3.25 -> 0.75 above 2 -> 1.25
  EXPECT_DOUBLE_EQ(reflect_into_bounds(1.0, 0.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(reflect_into_bounds(std::nan(""), 0.0, 1.0), 0.0);
  Random random(23);
  for (int i = 0; i < 10000; ++i) {
    const double value = reflect_into_bounds(random.uniform(-1e6, 1e6), -1.0, 4.0);
    ASSERT_GE(value, -1.0);
    ASSERT_LE(value, 4.0);
  }
}

TEST(GaOperators, InitialDrawsFollowEachGenesDistribution) {
  const GenomeSpec spec({{"uniform", 2.0, 4.0}, {"exponential", 0.0, 20.0, InitialDraw::exponential, 5.0}});
  Random random(29);
  Genome genome(2);
  double sum_uniform = 0.0, sum_exponential = 0.0;
  const int rounds = 40000;
  for (int i = 0; i < rounds; ++i) {
    spec.draw(random, genome);
    ASSERT_TRUE(spec.contains(genome));
    sum_uniform += genome(0);
    sum_exponential += genome(1);
  }
  EXPECT_NEAR(sum_uniform / rounds, 3.0, 0.02);
  EXPECT_NEAR(sum_exponential / rounds, 0.2, 0.005);  // mean 1 / rate
}

TEST(GaOperators, GenomeSpecRefusesBadGenes) {
  EXPECT_THROW(GenomeSpec(std::vector<GeneSpec>{}), std::invalid_argument);
  EXPECT_THROW(GenomeSpec({{"a", 1.0, 1.0}}), std::invalid_argument);
  EXPECT_THROW(GenomeSpec({{"a", 0.0, 1.0}, {"a", 0.0, 1.0}}), std::invalid_argument);
  EXPECT_THROW(GenomeSpec({{"a", 0.0, 1.0, InitialDraw::exponential, 0.0}}), std::invalid_argument);
  EXPECT_EQ(crossover_from_string("sbx"), Crossover::sbx);
  EXPECT_EQ(crossover_from_string("SBX"), std::nullopt);
}

// A problem that breaks its contract in a chosen way.
class BadProblem : public Problem {
 public:
  enum class Fault { none, nan_score, unfilled, resized };
  explicit BadProblem(Fault fault) : fault_(fault), spec_({{"x", 0.0, 1.0}}) {}
  const GenomeSpec& spec() const override { return spec_; }
  void evaluate(const Eigen::MatrixXd& genomes, std::span<const std::uint64_t>, Eigen::MatrixXd& scores) override {
    if (fault_ == Fault::resized) {
      scores.resize(genomes.rows() + 1, scores.cols());
      scores.setZero();
      return;
    }
    for (Eigen::Index i = 0; i < genomes.rows(); ++i)
      for (Eigen::Index t = 0; t < scores.cols(); ++t) scores(i, t) = genomes(i, 0);
    if (fault_ == Fault::nan_score) scores(0, 0) = std::nan("");
    if (fault_ == Fault::unfilled) scores(genomes.rows() - 1, scores.cols() - 1) = std::nan("");
  }
  std::string name() const override { return "bad"; }

 private:
  Fault fault_;
  GenomeSpec spec_;
};

TEST(GaOperators, EvaluationChecksLiveInTheWrapper) {
  const std::vector<std::uint64_t> seeds{1, 2, 3};
  Eigen::MatrixXd genomes(2, 1), scores;
  genomes << 0.25, 0.75;
  BadProblem good(BadProblem::Fault::none);
  evaluate_checked(good, genomes, seeds, scores);
  EXPECT_EQ(scores.rows(), 2);
  EXPECT_EQ(scores.cols(), 3);
  Eigen::VectorXd fitness;
  mean_fitness(scores, fitness);
  EXPECT_EQ(fitness(1), 0.75);

  for (const auto fault : {BadProblem::Fault::nan_score, BadProblem::Fault::unfilled, BadProblem::Fault::resized}) {
    BadProblem bad(fault);
    EXPECT_THROW(evaluate_checked(bad, genomes, seeds, scores), ProblemError);
  }
  Eigen::MatrixXd outside(1, 1);
  outside << 1.5;
  try {
    evaluate_checked(good, outside, seeds, scores);
    FAIL() << "a genome outside the bounds was evaluated";
  } catch (const ProblemError& error) {
    EXPECT_NE(std::string(error.what()).find("gene 'x' = 1.5 is outside [0, 1]"), std::string::npos) << error.what();
  }
  EXPECT_THROW(evaluate_checked(good, Eigen::MatrixXd(2, 2), seeds, scores), ProblemError);
  EXPECT_THROW(evaluate_checked(good, genomes, {}, scores), ProblemError);
}

}  // namespace
}  // namespace forage::ga
