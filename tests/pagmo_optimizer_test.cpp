// pagmo's algorithms as forage optimisers: they maximise (not minimise) the
// fitness, keep the budget, and a run saved and resumed through the checkpoint
// continues bit for bit, for every algorithm offered; then through the forage
// binary: evolve --optimizer pagmo:NAME, resume, thread counts, refusals.
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <span>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "core/input_error.hpp"
#include "optimisers/pagmo_optimizer.hpp"
#include "optimisers/test_problems.hpp"
#include "ga/algorithm.hpp"
#include "ga/checkpoint.hpp"
#include "ga/genome.hpp"
#include "ga/history.hpp"
#include "sim/strategy.hpp"
#include "tests/support/forage_process.hpp"

namespace forage {
namespace {

using namespace test_support;

namespace fs = std::filesystem;
using evaluators::pagmo_algorithm_names;
using evaluators::run_pagmo_optimizer;

ga::GaSettings settings(int generations) {
  ga::GaSettings settings;
  settings.population = 10;
  settings.generations = generations;
  settings.trials = 2;
  settings.seed = 5;
  return settings;
}

// Everything but the wall clock, bit for bit.
void expect_same_run(const ga::GaState& a, const ga::GaState& b, const std::string& what) {
  EXPECT_EQ(a.generation, b.generation) << what;
  EXPECT_EQ(a.population.genomes, b.population.genomes) << what;
  EXPECT_EQ(a.population.fitness, b.population.fitness) << what;
  EXPECT_EQ(a.population.trial_scores, b.population.trial_scores) << what;
  EXPECT_EQ(a.trial_seeds, b.trial_seeds) << what;
  EXPECT_EQ(a.random.state(), b.random.state()) << what;
  EXPECT_EQ(a.best_genome, b.best_genome) << what;
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.best_fitness), std::bit_cast<std::uint64_t>(b.best_fitness)) << what;
  EXPECT_EQ(a.evaluations, b.evaluations) << what;
  // (Not the optimizer state's bytes: pagmo's archives are not canonical. What
  // it does next is checked by the populations and history that follow.)
  ASSERT_EQ(a.history.size(), b.history.size()) << what;
  for (std::size_t i = 0; i < a.history.size(); ++i) {
    ga::HistoryRow x = a.history[i], y = b.history[i];
    x.evaluations_per_second = y.evaluations_per_second = x.wall_seconds = y.wall_seconds = 0.0;
    EXPECT_EQ(x, y) << what << ", history row " << i;
  }
}

TEST(PagmoOptimizer, MaximisesTheFitness) {
  // The sphere's fitness is -|x - 1|^2 (best 0; a random genome scores about
  // -68): minimising instead would run to the far corner, -7 * 6.12^2 = -262.
  evaluators::TestProblemSettings shape;
  shape.optimum = 1.0;
  evaluators::SphereProblem sphere(shape);
  for (const std::string name : {"cmaes", "sade", "pso_gen"}) {
    ga::GaState state = ga::GaState::start(settings(60));
    ASSERT_EQ(run_pagmo_optimizer(name, sphere, state, {}), ga::StopReason::generations) << name;
    EXPECT_GT(state.best_fitness, -10.0) << name;
    EXPECT_GT(state.history.back().mean, state.history.front().mean) << name;
  }
}

TEST(PagmoOptimizer, KeepsTheBudgetAndScoresEveryGenomeOfAGenerationOnTheSameSeeds) {
  evaluators::SphereProblem sphere;
  evaluators::NoisyProblem noisy(sphere, 1.0);
  for (const auto& name : pagmo_algorithm_names()) {
    ga::GaState state = ga::GaState::start(settings(6));
    run_pagmo_optimizer(name, noisy, state, {});
    const std::int64_t budget = 10 * 6 * 2;  // population x generations x trials
    const std::int64_t before_last = state.history[state.history.size() - 2].evaluations;
    EXPECT_GE(state.evaluations, budget) << name;
    EXPECT_LT(before_last, budget) << name;  // it stopped at the first generation that reached it
    EXPECT_EQ(state.population.size(), 10) << name;
    EXPECT_EQ(state.trial_seeds.size(), 2u) << name;
    // Fitness is the mean of the trial scores kept for each genome.
    Eigen::VectorXd mean;
    ga::mean_fitness(state.population.trial_scores, mean);
    EXPECT_EQ(mean, state.population.fitness) << name;
  }
}

TEST(PagmoOptimizer, EveryAlgorithmResumesFromItsCheckpointBitForBit) {
  evaluators::RastriginProblem rastrigin;
  evaluators::NoisyProblem noisy(rastrigin, 0.5);
  for (const ga::Encoding encoding : {ga::Encoding::natural, ga::Encoding::scaled})
    for (const auto& name : pagmo_algorithm_names()) {
      const std::string what = name + (encoding == ga::Encoding::scaled ? " (scaled)" : " (natural)");
      ga::GaSettings run_settings = settings(8);
      run_settings.encoding = encoding;
      ga::GaState straight = ga::GaState::start(run_settings);
      run_pagmo_optimizer(name, noisy, straight, {});

      ga::GaState first = ga::GaState::start(run_settings);
      std::string saved;
      run_pagmo_optimizer(name, noisy, first, [&](const ga::GaState& state) {
        saved = ga::serialise_state(state);
        return state.generation < 3;
      });
      ga::GaState resumed = ga::parse_state(saved, "checkpoint");
      ASSERT_EQ(resumed.generation, 3) << what;
      EXPECT_FALSE(resumed.optimizer_state.empty()) << what;
      run_pagmo_optimizer(name, noisy, resumed, {});
      expect_same_run(straight, resumed, what);
    }
}

// Seven genes on [0, 1] whose scaled coordinates are logarithmic near 0 (as
// the CPFA's p_r): fitness = -sum (x - 0.02)^2, best near the low bound.
class KneedProblem : public ga::Problem {
 public:
  KneedProblem() : spec_(genes()) {}
  const ga::GenomeSpec& spec() const override { return spec_; }
  void evaluate(const Eigen::MatrixXd& genomes, std::span<const std::uint64_t> trial_seeds,
                Eigen::MatrixXd& trial_scores) override {
    trial_scores.resize(genomes.rows(), static_cast<Eigen::Index>(trial_seeds.size()));
    for (Eigen::Index i = 0; i < genomes.rows(); ++i)
      trial_scores.row(i).setConstant(-(genomes.row(i).array() - 0.02).square().sum());
  }
  std::string name() const override { return "kneed"; }

 private:
  static std::vector<ga::GeneSpec> genes() {
    std::vector<ga::GeneSpec> genes;
    for (int g = 0; g < 7; ++g) {
      ga::GeneSpec gene{"x" + std::to_string(g), 0.0, 1.0};
      gene.knee = 1e-3;
      genes.push_back(gene);
    }
    return genes;
  }
  ga::GenomeSpec spec_;
};

TEST(PagmoOptimizer, SearchesInTheGasEncodingFromTheGasFirstGeneration) {
  KneedProblem problem;
  Eigen::MatrixXd first_genomes[2];
  for (const ga::Encoding encoding : {ga::Encoding::natural, ga::Encoding::scaled}) {
    ga::GaSettings one_generation = settings(1);
    one_generation.encoding = encoding;
    ga::GaState pagmo_state = ga::GaState::start(one_generation);
    run_pagmo_optimizer("cmaes", problem, pagmo_state, {});
    ga::GeneticAlgorithm algorithm(ga::GaState::start(one_generation));
    algorithm.run(problem);
    const ga::GaState& ga_state = algorithm.state();
    ASSERT_EQ(pagmo_state.generation, 1);
    ASSERT_EQ(ga_state.generation, 1);
    EXPECT_EQ(pagmo_state.population.genomes, ga_state.population.genomes);
    EXPECT_EQ(pagmo_state.trial_seeds, ga_state.trial_seeds);
    EXPECT_EQ(pagmo_state.population.fitness, ga_state.population.fitness);
    first_genomes[encoding == ga::Encoding::scaled ? 1 : 0] = pagmo_state.population.genomes;

    // Later generations stay in the bounds in either coordinates.
    ga::GaState longer = ga::GaState::start([&] {
      ga::GaSettings more = settings(10);
      more.encoding = encoding;
      return more;
    }());
    run_pagmo_optimizer("cmaes", problem, longer, {});
    EXPECT_GE(longer.population.genomes.minCoeff(), 0.0);
    EXPECT_LE(longer.population.genomes.maxCoeff(), 1.0);
  }
  // The scaled draw puts far more genes near the low bound than the natural one.
  const auto near_low = [](const Eigen::MatrixXd& genomes) { return (genomes.array() < 0.01).count(); };
  EXPECT_GT(near_low(first_genomes[1]), near_low(first_genomes[0]) + 5)
      << first_genomes[0] << "\n\n" << first_genomes[1];
}

TEST(PagmoOptimizer, PopulationsPagmoCannotRunAreRefusedUpFront) {
  try {
    evaluators::check_pagmo_algorithm("sade", 4, 7, "--optimizer");
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("pagmo:sade with population = 4"), std::string::npos) << error.what();
  }
  EXPECT_NO_THROW(evaluators::check_pagmo_algorithm("sade", 7, 7, "--optimizer"));
  EXPECT_THROW(evaluators::check_pagmo_algorithm("nsga9", 10, 7, "--optimizer"), InputError);
}

// --- Through the forage binary -------------------------------------------

const std::string kWorld = " --set duration=120 --set robots=6 --set resources=200 --set arena_size=10";
const std::string kSettings = kWorld + " --set population=8 --set trials=2 --seed 3";

// history.csv without its wall-clock columns (evaluations_per_second, wall_seconds).
std::string history_without_clock(const fs::path& dir) {
  const ga::GaState state = ga::load_checkpoint((dir / "checkpoint.bin").string());
  std::vector<ga::HistoryRow> rows = state.history;
  for (auto& row : rows) row.evaluations_per_second = row.wall_seconds = 0.0;
  return ga::history_csv(rows, state.gene_names);
}

TEST(PagmoCli, CmaesEvolvesCheckpointsAndResumesExactlyAtAnyThreadCount) {
  const fs::path straight = scratch("straight"), resumed = scratch("resumed"), one_thread = scratch("one_thread");
  Result result = forage("evolve -d clustered --out " + straight.string() + kSettings +
                         " --set generations=4 --threads 2 --optimizer pagmo:cmaes");
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("Chosen on fresh seeds"), std::string::npos) << result.output;
  const sim::StrategyFile best = sim::load_strategy((straight / "best.yaml").string());
  EXPECT_TRUE(std::holds_alternative<sim::CpfaParameters>(best.strategy));
  EXPECT_NE(read_whole_file((straight / "best.yaml").string()).find("optimizer pagmo:cmaes"), std::string::npos);

  result = forage("evolve -d clustered --out " + resumed.string() + kSettings +
                  " --set generations=2 --threads 2 --optimizer pagmo:cmaes");
  ASSERT_EQ(result.status, 0) << result.output;
  result = forage("resume " + resumed.string() + " --generations 4 --threads 1");
  ASSERT_EQ(result.status, 0) << result.output;

  result = forage("evolve -d clustered --out " + one_thread.string() + kSettings +
                  " --set generations=4 --threads 1 --optimizer pagmo:cmaes");
  ASSERT_EQ(result.status, 0) << result.output;

  const std::string expected = history_without_clock(straight);
  EXPECT_EQ(history_without_clock(resumed), expected);
  EXPECT_EQ(history_without_clock(one_thread), expected);
  expect_same_run(ga::load_checkpoint((straight / "checkpoint.bin").string()),
                  ga::load_checkpoint((one_thread / "checkpoint.bin").string()), "threads 1 vs 2");
  const auto parameters = [](const fs::path& dir) {
    return sim::to_vector(std::get<sim::CpfaParameters>(sim::load_strategy((dir / "best.yaml").string()).strategy));
  };
  EXPECT_EQ(parameters(resumed), parameters(straight));
}

TEST(PagmoCli, BadPagmoSettingsAreRefusedBeforeAnythingIsWritten) {
  const fs::path dir = scratch("refused");
  // (elites=1: the default 4 elites need a population of 5 before pagmo is asked.)
  Result result = forage("evolve -d uniform --out " + dir.string() + kWorld +
                         " --set trials=2 --seed 3 --set population=4 --set elites=1 --optimizer pagmo:sade");
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("population = 4"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(dir));
  result = forage("evolve -d uniform --out " + dir.string() + kSettings + " --optimizer pagmo:nope");
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("pagmo:cmaes"), std::string::npos) << result.output;  // lists what exists
  EXPECT_FALSE(fs::exists(dir));
}

TEST(PagmoCli, EvolveHelpListsEveryOptimizer) {
  const Result help = forage("evolve --help");
  EXPECT_EQ(help.status, 0);
  for (const std::string name : {"nlopt:GN_ESCH", "pagmo:cmaes", "pagmo:sade", "pagmo:de1220", "pagmo:pso_gen",
                                 "pagmo:xnes", "pagmo:sga"})
    EXPECT_NE(help.output.find(name), std::string::npos) << name;
}

TEST(PagmoCli, TheOptimizerOfARunCannotBeChanged) {
  const fs::path dir = scratch("changed");
  ASSERT_EQ(forage("evolve -d uniform --out " + dir.string() + kSettings + " --set generations=1").status, 0);
  const std::string before = read_whole_file((dir / "checkpoint.bin").string());
  const Result result = forage("evolve -d uniform --out " + dir.string() + kSettings +
                               " --set generations=2 --resume --force --optimizer pagmo:cmaes");
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("cannot be changed"), std::string::npos) << result.output;
  EXPECT_EQ(read_whole_file((dir / "checkpoint.bin").string()), before);
}

}  // namespace
}  // namespace forage
