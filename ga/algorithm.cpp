#include "ga/algorithm.hpp"

#include <cmath>

#include <fmt/format.h>

#include "ga/operators.hpp"

namespace forage::ga {

const char* describe(StopReason reason) {
  switch (reason) {
    case StopReason::none: return "running";
    case StopReason::generations: return "generation count reached";
    case StopReason::target_fitness: return "target fitness reached";
    case StopReason::stalled: return "no improvement for stall_generations generations";
    case StopReason::wall_time: return "wall-time limit reached";
    case StopReason::requested: return "stop requested";
  }
  return "unknown";
}

GaState GaState::start(const GaSettings& settings, std::string context) {
  GaState state;
  state.settings = settings;
  state.context = std::move(context);
  state.random.reseed(settings.seed);
  return state;
}

std::string config_text(const GaState& state) {
  std::string text = canonical_settings_text(state.settings);
  text += state.context;
  if (!text.empty() && text.back() != '\n') text += '\n';
  return text;
}

GeneticAlgorithm::GeneticAlgorithm(GaState state)
    : state_(std::move(state)), session_start_(std::chrono::steady_clock::now()) {}

void GeneticAlgorithm::breed(const GenomeSpec& spec) {
  const GaSettings& settings = state_.settings;
  const Population& parents = state_.population;
  const Eigen::Index size = settings.population;
  next_genomes_.resize(size, spec.size());
  fittest_first(parents.fitness, order_);
  const auto elites = std::min<Eigen::Index>(settings.elites, parents.size());
  for (Eigen::Index i = 0; i < elites; ++i) next_genomes_.row(i) = parents.genomes.row(order_[static_cast<std::size_t>(i)]);
  const CrossoverSettings crossover_settings = settings.crossover_settings();
  Genome child(spec.size());
  Random& random = state_.random;
  for (Eigen::Index i = elites; i < size; ++i) {
    const Eigen::Index a = tournament_select(parents.fitness, settings.tournament, random);
    const Eigen::Index b = tournament_select(parents.fitness, settings.tournament, random);
    if (random.bernoulli(settings.crossover_rate))
      crossover(crossover_settings, spec, parents.genomes.row(a).transpose(), parents.genomes.row(b).transpose(), child,
                random);
    else
      child = parents.genomes.row(a).transpose();
    mutate_gaussian(spec, settings.mutation_rate, settings.mutation_sigma, child, random);
    next_genomes_.row(i) = child.transpose();
  }
}

void GeneticAlgorithm::step(Problem& problem) {
  const auto started = std::chrono::steady_clock::now();
  const GenomeSpec& spec = problem.spec();
  const std::vector<std::string> names = spec.names();
  if (state_.generation == 0 && state_.gene_names.empty()) state_.gene_names = names;
  if (names != state_.gene_names)
    throw ProblemError(fmt::format("{}: its genes do not match the run's genes (a different problem?)", problem.name()));

  if (state_.generation == 0 || state_.population.size() == 0) {
    next_genomes_.resize(state_.settings.population, spec.size());
    Genome genome(spec.size());
    for (Eigen::Index i = 0; i < next_genomes_.rows(); ++i) {
      spec.draw(state_.random, genome);
      next_genomes_.row(i) = genome.transpose();
    }
  } else {
    breed(spec);
  }
  state_.population.genomes.swap(next_genomes_);

  state_.trial_seeds.resize(static_cast<std::size_t>(state_.settings.trials));
  for (auto& seed : state_.trial_seeds) seed = state_.random.next();

  evaluate_checked(problem, state_.population.genomes, state_.trial_seeds, state_.population.trial_scores);
  mean_fitness(state_.population.trial_scores, state_.population.fitness);
  state_.evaluations += state_.population.size() * static_cast<std::int64_t>(state_.trial_seeds.size());

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  record(spec, seconds);
  ++state_.generation;
}

HistoryRow population_statistics(const Population& population, const GenomeSpec& spec) {
  const Eigen::Index size = population.size();
  const Eigen::VectorXd& fitness = population.fitness;
  HistoryRow row;
  Eigen::Index best = 0;
  double sum = 0.0;
  for (Eigen::Index i = 0; i < size; ++i) {
    sum += fitness(i);
    if (fitness(i) > fitness(best)) best = i;
  }
  row.best = fitness(best);
  row.mean = sum / static_cast<double>(size);
  double squares = 0.0;
  for (Eigen::Index i = 0; i < size; ++i) squares += (fitness(i) - row.mean) * (fitness(i) - row.mean);
  row.sd = size > 1 ? std::sqrt(squares / static_cast<double>(size - 1)) : 0.0;

  // Diversity: per gene, the population SD over the gene's range; averaged.
  const Eigen::MatrixXd& genomes = population.genomes;
  double diversity = 0.0;
  for (Eigen::Index g = 0; g < genomes.cols(); ++g) {
    double gene_sum = 0.0;
    for (Eigen::Index i = 0; i < size; ++i) gene_sum += genomes(i, g);
    const double gene_mean = gene_sum / static_cast<double>(size);
    double gene_squares = 0.0;
    for (Eigen::Index i = 0; i < size; ++i) gene_squares += (genomes(i, g) - gene_mean) * (genomes(i, g) - gene_mean);
    diversity += std::sqrt(gene_squares / static_cast<double>(size)) / spec.range()(g);
  }
  row.diversity = genomes.cols() > 0 ? diversity / static_cast<double>(genomes.cols()) : 0.0;
  row.best_genome = genomes.row(best).transpose();
  return row;
}

void GeneticAlgorithm::record(const GenomeSpec& spec, double step_seconds) {
  const Population& population = state_.population;
  const Eigen::Index size = population.size();
  HistoryRow row = population_statistics(population, spec);
  row.generation = state_.generation;

  row.evaluations = state_.evaluations;
  const double generation_evaluations = static_cast<double>(size) * static_cast<double>(state_.trial_seeds.size());
  row.evaluations_per_second = step_seconds > 0.0 ? generation_evaluations / step_seconds : 0.0;
  state_.wall_seconds += step_seconds;
  row.wall_seconds = state_.wall_seconds;

  if (state_.best_generation < 0 || row.best > state_.best_fitness) {
    state_.best_fitness = row.best;
    state_.best_genome = row.best_genome;
    state_.best_generation = state_.generation;
  }
  state_.history.push_back(std::move(row));
}

StopReason GeneticAlgorithm::stop_reason() const {
  const GaSettings& settings = state_.settings;
  if (state_.generation >= settings.generations) return StopReason::generations;
  if (state_.best_generation >= 0) {
    if (settings.target_fitness && state_.best_fitness >= *settings.target_fitness) return StopReason::target_fitness;
    // Generations completed since the best was found (the best's own excluded).
    if (settings.stall_generations > 0 &&
        state_.generation - 1 - state_.best_generation >= settings.stall_generations)
      return StopReason::stalled;
  }
  if (settings.wall_time_limit > 0.0) {
    const double session =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - session_start_).count();
    if (session >= settings.wall_time_limit) return StopReason::wall_time;
  }
  return StopReason::none;
}

StopReason GeneticAlgorithm::run(Problem& problem, const std::function<bool(const GaState&)>& after_generation) {
  for (;;) {
    const StopReason reason = stop_reason();
    if (reason != StopReason::none) return reason;
    step(problem);
    if (after_generation && !after_generation(state_)) return StopReason::requested;
  }
}

}  // namespace forage::ga
