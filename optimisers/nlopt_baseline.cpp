// NLopt's global optimisers (GN_ESCH, GN_CRS2_LM, GN_ISRES) driven generation by generation as GA baselines.
#include "optimisers/nlopt_baseline.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlopt.hpp>

namespace forage::evaluators {

namespace {

nlopt::algorithm algorithm_from_name(const std::string& name) {
  if (name == "GN_ESCH") return nlopt::GN_ESCH;
  if (name == "GN_CRS2_LM") return nlopt::GN_CRS2_LM;
  if (name == "GN_ISRES") return nlopt::GN_ISRES;
  throw std::invalid_argument("unknown NLopt baseline " + name);
}

// A history row with the same statistics as the GA's (ga/algorithm.cpp).
ga::HistoryRow block_row(const ga::GaState& state, const ga::GenomeSpec& spec, double block_seconds) {
  const ga::Population& population = state.population;
  const Eigen::Index size = population.size();
  ga::HistoryRow row = ga::population_statistics(population, spec);
  row.generation = state.generation;
  row.evaluations = state.evaluations;
  row.evaluations_per_second =
      block_seconds > 0.0 ? static_cast<double>(size * population.trial_scores.cols()) / block_seconds : 0.0;
  row.wall_seconds = state.wall_seconds;
  return row;
}

struct BaselineRun {
  BaselineRun(ga::Problem& problem_, ga::GaState& state_, const std::function<bool(const ga::GaState&)>& after_block_)
      : problem(problem_), state(state_), after_block(after_block_) {}
  ga::Problem& problem;
  ga::GaState& state;
  const std::function<bool(const ga::GaState&)>& after_block;
  nlopt::opt* optimiser = nullptr;
  Eigen::MatrixXd block_genomes;
  Eigen::MatrixXd block_scores;
  Eigen::Index filled = 0;
  Eigen::MatrixXd one_genome;
  Eigen::MatrixXd one_scores;
  std::chrono::steady_clock::time_point block_start;
  bool stop = false;
  std::int64_t evaluated = 0;
  std::int64_t budget = 0;

  void begin_block() {
    const auto trials = static_cast<std::size_t>(state.settings.trials);
    state.trial_seeds.resize(trials);
    for (auto& seed : state.trial_seeds) seed = state.random.next();
    block_genomes.resize(state.settings.population, problem.spec().size());
    block_scores.resize(state.settings.population, static_cast<Eigen::Index>(trials));
    filled = 0;
    block_start = std::chrono::steady_clock::now();
  }

  void finish_block() {
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - block_start).count();
    state.population.genomes = block_genomes.topRows(filled);
    state.population.trial_scores = block_scores.topRows(filled);
    ga::mean_fitness(state.population.trial_scores, state.population.fitness);
    state.evaluations += filled * state.population.trial_scores.cols();
    state.wall_seconds += seconds;
    ga::HistoryRow row = block_row(state, problem.spec(), seconds);
    if (state.best_generation < 0 || row.best > state.best_fitness) {
      state.best_fitness = row.best;
      state.best_genome = row.best_genome;
      state.best_generation = state.generation;
    }
    state.history.push_back(std::move(row));
    ++state.generation;
    filled = 0;
    if (after_block && !after_block(state)) stop = true;
  }

  double objective(const std::vector<double>& x) {
    // NLopt's CRS2 can overrun maxeval by an evaluation; the budget is ours to keep.
    if (stop || evaluated >= budget) {
      optimiser->force_stop();
      return -std::numeric_limits<double>::max();
    }
    ++evaluated;
    if (filled == 0) begin_block();
    const ga::GenomeSpec& spec = problem.spec();
    one_genome.resize(1, spec.size());
    for (Eigen::Index g = 0; g < spec.size(); ++g)  // NLopt keeps to the bounds; clamp against rounding
      one_genome(0, g) = std::clamp(x[static_cast<std::size_t>(g)], spec.low()(g), spec.high()(g));
    ga::evaluate_checked(problem, one_genome, state.trial_seeds, one_scores);
    block_genomes.row(filled) = one_genome.row(0);
    block_scores.row(filled) = one_scores.row(0);
    ++filled;
    Eigen::VectorXd fitness;
    ga::mean_fitness(one_scores, fitness);
    if (filled == block_genomes.rows()) {
      finish_block();
      if (stop) optimiser->force_stop();
    }
    return fitness(0);
  }
};

}  // namespace

ga::StopReason run_nlopt_baseline(const std::string& algorithm, ga::Problem& problem, ga::GaState& state,
                                  const std::function<bool(const ga::GaState&)>& after_block) {
  const ga::GenomeSpec& spec = problem.spec();
  const auto genes = static_cast<unsigned>(spec.size());
  if (state.gene_names.empty()) state.gene_names = spec.names();
  const ga::GaSettings& settings = state.settings;
  nlopt::opt optimiser(algorithm_from_name(algorithm), genes);
  optimiser.set_lower_bounds(std::vector<double>(spec.low().data(), spec.low().data() + genes));
  optimiser.set_upper_bounds(std::vector<double>(spec.high().data(), spec.high().data() + genes));
  const std::int64_t budget = static_cast<std::int64_t>(settings.population) * settings.generations;
  optimiser.set_maxeval(static_cast<int>(std::min<std::int64_t>(budget, 2000000000)));
  if (static_cast<unsigned>(settings.population) >= genes + 1)
    optimiser.set_population(static_cast<unsigned>(settings.population));
  // NLopt's own random numbers (start points, mutations) from the GA seed.
  nlopt::srand(settings.seed);

  BaselineRun run(problem, state, after_block);
  run.optimiser = &optimiser;
  run.budget = budget;
  optimiser.set_max_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* data) {
        return static_cast<BaselineRun*>(data)->objective(x);
      },
      &run);
  // The start point (used by CRS2 and ISRES as one member): the initial draw of docs/model.md section 4.
  Eigen::VectorXd start(spec.size());
  spec.draw(state.random, start);
  std::vector<double> x(start.data(), start.data() + genes);
  double best = 0.0;
  try {
    optimiser.optimize(x, best);
  } catch (const nlopt::forced_stop&) {
    // after_block asked to stop
  } catch (const nlopt::roundoff_limited&) {
    // finished as far as floating point allows
  }
  if (run.filled > 0 && !run.stop) run.finish_block();  // a last, partial block
  if (run.stop) return ga::StopReason::requested;
  return ga::StopReason::generations;
}

}  // namespace forage::evaluators
