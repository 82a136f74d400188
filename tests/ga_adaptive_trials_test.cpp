// Adaptive trials (GaSettings::adaptive_trials): every genome starts on the
// first of the generation's common seeds, the fitter half goes on to twice as
// many, and only those that finish the race become elites, parents or the
// run's best. Checked: the rounds and their seeds, who goes on, the cost, the
// elites, convergence on a noisy problem, the bit-for-bit resume and the
// settings' range.
#include <bit>
#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "core/input_error.hpp"
#include "optimisers/test_problems.hpp"
#include "ga/algorithm.hpp"
#include "ga/checkpoint.hpp"

namespace forage::ga {
namespace {

using evaluators::NoisyProblem;
using evaluators::SphereProblem;

// Records every batch (the genomes and the seeds it was given); the score is
// the genome's x plus a seed-dependent offset, so the fitter genomes are known.
class BatchRecorder : public Problem {
 public:
  BatchRecorder() : spec_({{"x", 0.0, 1.0}, {"y", 0.0, 1.0}}) {}
  const GenomeSpec& spec() const override { return spec_; }
  void evaluate(const Eigen::MatrixXd& genomes, std::span<const std::uint64_t> seeds,
                Eigen::MatrixXd& scores) override {
    batches.push_back({genomes, {seeds.begin(), seeds.end()}});
    for (Eigen::Index i = 0; i < genomes.rows(); ++i)
      for (Eigen::Index t = 0; t < scores.cols(); ++t)
        scores(i, t) = genomes(i, 0) + static_cast<double>(seeds[static_cast<std::size_t>(t)] % 7) / 100.0;
  }
  struct Batch {
    Eigen::MatrixXd genomes;
    std::vector<std::uint64_t> seeds;
  };
  std::vector<Batch> batches;

 private:
  GenomeSpec spec_;
};

GaSettings racing_settings(int adaptive_trials) {
  GaSettings settings;
  settings.population = 20;
  settings.generations = 3;
  settings.trials = 4;
  settings.adaptive_trials = adaptive_trials;
  settings.elites = 2;
  settings.seed = 5;
  return settings;
}

// NaN-aware bit equality of two score matrices (NaN = not run).
bool same_scores(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (std::bit_cast<std::uint64_t>(a.data()[i]) != std::bit_cast<std::uint64_t>(b.data()[i])) return false;
  return true;
}

TEST(GaAdaptiveTrials, TheFitterHalfRunsOnTheNextSeedsOfTheSameCommonSeeds) {
  BatchRecorder problem;
  GeneticAlgorithm ga(GaState::start(racing_settings(1)));
  ga.set_generation_limit(1);
  ga.run(problem);
  // 20 genomes on seed 1, 10 on seed 2, 5 on seeds 3-4: three batches.
  ASSERT_EQ(problem.batches.size(), 3u);
  const std::vector<std::uint64_t>& seeds = ga.state().trial_seeds;
  ASSERT_EQ(seeds.size(), 4u);
  const std::vector<Eigen::Index> rows{20, 10, 5};
  const std::vector<std::vector<std::uint64_t>> expected_seeds{
      {seeds[0]}, {seeds[1]}, {seeds[2], seeds[3]}};
  for (std::size_t b = 0; b < 3; ++b) {
    EXPECT_EQ(problem.batches[b].genomes.rows(), rows[b]) << "round " << b;
    EXPECT_EQ(problem.batches[b].seeds, expected_seeds[b]) << "round " << b;
  }
  // Every seed is common: each round's genomes score in x order, so the round's
  // survivors are the largest x of the round before.
  for (std::size_t b = 1; b < 3; ++b) {
    const Eigen::VectorXd before = problem.batches[b - 1].genomes.col(0);
    const Eigen::VectorXd after = problem.batches[b].genomes.col(0);
    std::vector<double> sorted(before.data(), before.data() + before.size());
    std::sort(sorted.rbegin(), sorted.rend());
    const std::set<double> fittest(sorted.begin(), sorted.begin() + after.size());
    const std::set<double> went_on(after.data(), after.data() + after.size());
    EXPECT_EQ(went_on, fittest) << "round " << b;
  }
  const Population& population = ga.state().population;
  Eigen::Index finished = 0;
  for (Eigen::Index i = 0; i < population.size(); ++i) finished += population.fully_evaluated(i) ? 1 : 0;
  EXPECT_EQ(finished, 5);
  EXPECT_EQ(ga.state().evaluations, 20 + 10 + 5 * 2);  // instead of 20 x 4
  EXPECT_EQ(ga.state().history.back().evaluations, 40);
}

TEST(GaAdaptiveTrials, ElitesAndTheBestComeFromThoseThatRanEveryTrial) {
  SphereProblem sphere;
  NoisyProblem noisy(sphere, 30.0);  // noise that can put a dropped genome's short mean above a finisher's
  GaSettings settings = racing_settings(1);
  settings.generations = 1;
  GeneticAlgorithm ga(GaState::start(settings));
  bool dropped_above = false;
  for (int generation = 0; generation < 10; ++generation) {
    ga.set_generation_limit(generation + 1);
    const Population before = ga.state().population;
    ga.step(noisy);
    const GaState& state = ga.state();
    // The best of the generation and the run's champion ran every trial.
    bool best_found = false;
    for (Eigen::Index i = 0; i < state.population.size(); ++i)
      if (state.population.fully_evaluated(i) && Genome(state.population.genomes.row(i).transpose()) == state.best_genome)
        best_found = true;
    EXPECT_TRUE(best_found) << "generation " << generation;
    if (generation == 0) continue;
    // Elites (rows 0, 1) are the two fittest of the previous generation's finishers.
    std::vector<std::pair<double, Eigen::Index>> finishers;
    for (Eigen::Index i = 0; i < before.size(); ++i)
      if (before.fully_evaluated(i)) finishers.emplace_back(-before.fitness(i), i);
    std::stable_sort(finishers.begin(), finishers.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t e = 0; e < 2; ++e)
      EXPECT_EQ(Genome(state.population.genomes.row(static_cast<Eigen::Index>(e))),
                Genome(before.genomes.row(finishers[e].second)))
          << "generation " << generation << ", elite " << e;
    // A dropped genome whose short mean beats the second finisher would have
    // been an elite had elites been chosen from everyone: the check can fail.
    for (Eigen::Index i = 0; i < before.size(); ++i)
      if (!before.fully_evaluated(i) && before.fitness(i) > -finishers[1].first) dropped_above = true;
  }
  EXPECT_TRUE(dropped_above);
}

TEST(GaAdaptiveTrials, ConvergesOnANoisySphereForHalfTheEvaluations) {
  SphereProblem sphere;
  NoisyProblem noisy(sphere, 2.0);
  GaSettings settings = GaSettings::classic({});
  settings.population = 60;
  settings.generations = 60;
  settings.trials = 8;
  settings.seed = 12;
  GeneticAlgorithm every_trial(GaState::start(settings));
  every_trial.run(noisy);
  settings.adaptive_trials = 2;  // 60 x 2, 30 x 2, 15 x 4: 240 per generation instead of 480
  GeneticAlgorithm racing(GaState::start(settings));
  racing.run(noisy);
  EXPECT_EQ(racing.state().evaluations * 2, every_trial.state().evaluations);
  EXPECT_GE(sphere.value(racing.state().best_genome), -1.0);
}

TEST(GaAdaptiveTrials, ResumesBitForBitFromACheckpoint) {
  SphereProblem sphere;
  NoisyProblem noisy(sphere, 2.0);
  GaSettings settings = racing_settings(1);
  settings.generations = 6;
  settings.elite_scores = EliteScores::accumulate;
  GeneticAlgorithm straight(GaState::start(settings));
  straight.run(noisy);
  GeneticAlgorithm first(GaState::start(settings));
  first.run(noisy, [](const GaState& state) { return state.generation < 3; });
  const GaState reloaded = parse_state(serialise_state(first.state()), "memory");
  EXPECT_TRUE(same_scores(reloaded.population.trial_scores, first.state().population.trial_scores));
  GeneticAlgorithm resumed(reloaded);
  resumed.run(noisy);
  const GaState& a = straight.state();
  const GaState& b = resumed.state();
  EXPECT_EQ(a.population.genomes, b.population.genomes);
  EXPECT_EQ(a.population.fitness, b.population.fitness);
  EXPECT_TRUE(same_scores(a.population.trial_scores, b.population.trial_scores));
  EXPECT_EQ(a.population.trial_counts, b.population.trial_counts);
  EXPECT_EQ(a.random.state(), b.random.state());
  EXPECT_EQ(a.best_genome, b.best_genome);
  EXPECT_EQ(a.best_fitness, b.best_fitness);
  EXPECT_EQ(a.evaluations, b.evaluations);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t g = 0; g < a.history.size(); ++g) {
    EXPECT_EQ(a.history[g].best, b.history[g].best);
    EXPECT_EQ(a.history[g].evaluations, b.history[g].evaluations);
  }
}

TEST(GaAdaptiveTrials, ACheckpointWithUnrunTrialsIsRefusedWithoutAdaptiveTrials) {
  SphereProblem sphere;
  NoisyProblem noisy(sphere, 2.0);
  GeneticAlgorithm ga(GaState::start(racing_settings(1)));
  ga.run(noisy);
  GaState state = ga.state();
  state.settings.adaptive_trials = 0;  // the same scores, claimed to be a plain run
  try {
    parse_state(serialise_state(state), "run/checkpoint.bin");
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("trial score that is not a number"), std::string::npos) << error.what();
  }
}

TEST(GaAdaptiveTrials, MustStartBelowTheTrialCount) {
  EXPECT_EQ(load_ga_settings_text("trials: 4\nadaptive_trials: 3\n", "ga.yaml").adaptive_trials, 3);
  try {
    load_ga_settings_text("trials: 4\nadaptive_trials: 4\n", "ga.yaml");
    FAIL() << "accepted";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("ga.yaml"), std::string::npos) << message;
    EXPECT_NE(message.find("adaptive_trials"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace forage::ga
