#include "ga/algorithm.hpp"

#include <algorithm>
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

void draw_initial_coordinates(const GenomeSpec& spec, Encoding encoding, Random& random,
                              Eigen::Ref<Genome> coordinates) {
  if (encoding == Encoding::natural) {
    spec.draw(random, coordinates);
    return;
  }
  for (Eigen::Index g = 0; g < spec.size(); ++g) coordinates(g) = random.uniform();
}

void draw_initial(const GenomeSpec& spec, Encoding encoding, Random& random, Eigen::Ref<Genome> genome) {
  draw_initial_coordinates(spec, encoding, random, genome);
  if (encoding == Encoding::scaled)
    for (Eigen::Index g = 0; g < spec.size(); ++g) genome(g) = spec.from_unit(g, genome(g));
}

namespace {

// The search space of the scaled encoding: the same genes on [0, 1].
GenomeSpec unit_spec_of(const GenomeSpec& spec) {
  std::vector<GeneSpec> genes;
  for (const auto& gene : spec.genes()) genes.push_back({gene.name, 0.0, 1.0});
  return GenomeSpec(std::move(genes));
}

constexpr double smallest_step = 1e-3, largest_step = 0.5;

double step_size_of(const Population& population, Eigen::Index index, double fallback) {
  return population.step_sizes.size() == population.size() ? population.step_sizes(index) : fallback;
}

}  // namespace

void GeneticAlgorithm::make_child(const GenomeSpec& spec, const GenomeSpec& search_spec, Eigen::Index row) {
  const GaSettings& settings = state_.settings;
  const Population& parents = state_.population;
  Random& random = state_.random;
  const bool scaled = settings.encoding == Encoding::scaled;
  const Eigen::Index a = tournament_select(parents.fitness, settings.tournament, random);
  const Eigen::Index b = tournament_select(parents.fitness, settings.tournament, random);
  for (Eigen::Index g = 0; g < spec.size(); ++g) {
    parent_a_(g) = scaled ? spec.to_unit(g, parents.genomes(a, g)) : parents.genomes(a, g);
    parent_b_(g) = scaled ? spec.to_unit(g, parents.genomes(b, g)) : parents.genomes(b, g);
  }
  const double step_a = step_size_of(parents, a, settings.mutation_sigma);
  double step = step_a;
  if (random.bernoulli(settings.crossover_rate)) {
    crossover(settings.crossover_settings(), search_spec, parent_a_, parent_b_, child_, random);
    step = std::sqrt(step_a * step_size_of(parents, b, settings.mutation_sigma));
  } else {
    child_ = parent_a_;
  }
  if (settings.mutation == Mutation::self_adaptive)
    step = std::clamp(step * std::exp(random.normal(0.0, 1.0) / std::sqrt(static_cast<double>(spec.size()))),
                      smallest_step, largest_step);
  else
    step = settings.mutation_sigma;
  mutate_gaussian(search_spec, settings.mutation_rate, step, child_, random);
  for (Eigen::Index g = 0; g < spec.size(); ++g)
    next_genomes_(row, g) = scaled ? spec.from_unit(g, child_(g)) : child_(g);
  next_step_sizes_(row) = step;
}

void GeneticAlgorithm::breed(const GenomeSpec& spec) {
  const GaSettings& settings = state_.settings;
  const Population& parents = state_.population;
  const Eigen::Index size = settings.population;
  next_genomes_.resize(size, spec.size());
  next_step_sizes_.resize(size);
  parent_a_.resize(spec.size());
  parent_b_.resize(spec.size());
  child_.resize(spec.size());
  fittest_first(parents.fitness, order_);
  const auto elites = std::min<Eigen::Index>(settings.elites, parents.size());
  carried_fitness_.resize(elites);
  carried_counts_.resize(elites);
  for (Eigen::Index i = 0; i < elites; ++i) {
    const Eigen::Index parent = order_[static_cast<std::size_t>(i)];
    next_genomes_.row(i) = parents.genomes.row(parent);
    next_step_sizes_(i) = step_size_of(parents, parent, settings.mutation_sigma);
    carried_fitness_(i) = parents.fitness(parent);
    carried_counts_(i) = parents.trial_counts.size() == parents.size()
                             ? parents.trial_counts(parent)
                             : static_cast<double>(parents.trial_scores.cols());
  }
  const GenomeSpec search_spec = settings.encoding == Encoding::scaled ? unit_spec_of(spec) : spec;
  const Eigen::Index children_end = size - immigrant_count(settings);
  for (Eigen::Index i = elites; i < children_end; ++i) make_child(spec, search_spec, i);
  for (Eigen::Index i = children_end; i < size; ++i) {
    draw_initial(spec, settings.encoding, state_.random, child_);
    next_genomes_.row(i) = child_.transpose();
    next_step_sizes_(i) = settings.mutation_sigma;
  }
}

// With elite_scores: accumulate, an elite's fitness becomes the mean of all
// its trials: its earlier ones (carried) and this generation's.
void GeneticAlgorithm::merge_elite_scores() {
  Population& population = state_.population;
  const auto trials = static_cast<double>(population.trial_scores.cols());
  population.trial_counts.setConstant(population.size(), trials);
  if (state_.settings.elite_scores != EliteScores::accumulate) return;
  for (Eigen::Index i = 0; i < carried_counts_.size(); ++i) {
    const double count = carried_counts_(i) + trials;
    population.fitness(i) = (carried_fitness_(i) * carried_counts_(i) + population.fitness(i) * trials) / count;
    population.trial_counts(i) = count;
  }
}

void GeneticAlgorithm::step(Problem& problem) {
  const auto started = std::chrono::steady_clock::now();
  const GenomeSpec& spec = problem.spec();
  const std::vector<std::string> names = spec.names();
  if (state_.generation == 0 && state_.gene_names.empty()) state_.gene_names = names;
  if (names != state_.gene_names)
    throw ProblemError(fmt::format("{}: its genes do not match the run's genes (a different problem?)", problem.name()));

  carried_fitness_.resize(0);
  carried_counts_.resize(0);
  if (state_.generation == 0 || state_.population.size() == 0) {
    next_genomes_.resize(state_.settings.population, spec.size());
    Genome genome(spec.size());
    for (Eigen::Index i = 0; i < next_genomes_.rows(); ++i) {
      draw_initial(spec, state_.settings.encoding, state_.random, genome);
      next_genomes_.row(i) = genome.transpose();
    }
    next_step_sizes_.setConstant(state_.settings.population, state_.settings.mutation_sigma);
  } else {
    breed(spec);
  }
  state_.population.genomes.swap(next_genomes_);
  state_.population.step_sizes.swap(next_step_sizes_);

  state_.trial_seeds.resize(static_cast<std::size_t>(state_.settings.trials));
  for (auto& seed : state_.trial_seeds) seed = state_.random.next();

  evaluate_checked(problem, state_.population.genomes, state_.trial_seeds, state_.population.trial_scores);
  mean_fitness(state_.population.trial_scores, state_.population.fitness);
  merge_elite_scores();
  state_.evaluations += state_.population.size() * static_cast<std::int64_t>(state_.trial_seeds.size());

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  record_generation(state_, spec, seconds);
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

namespace {

// The champion (elite_scores: accumulate): the fittest among the individuals
// scored in more than one generation, or the fittest when there are none yet.
Eigen::Index champion_of(const Population& population) {
  const auto trials = static_cast<double>(population.trial_scores.cols());
  Eigen::Index champion = -1;
  for (Eigen::Index i = 0; i < population.size(); ++i)
    if (population.trial_counts(i) > trials && (champion < 0 || population.fitness(i) > population.fitness(champion)))
      champion = i;
  if (champion >= 0) return champion;
  champion = 0;
  for (Eigen::Index i = 1; i < population.size(); ++i)
    if (population.fitness(i) > population.fitness(champion)) champion = i;
  return champion;
}

}  // namespace

void record_generation(GaState& state, const GenomeSpec& spec, double step_seconds) {
  const Population& population = state.population;
  const Eigen::Index size = population.size();
  HistoryRow row = population_statistics(population, spec);
  row.generation = state.generation;

  row.evaluations = state.evaluations;
  const double generation_evaluations = static_cast<double>(size) * static_cast<double>(state.trial_seeds.size());
  row.evaluations_per_second = step_seconds > 0.0 ? generation_evaluations / step_seconds : 0.0;
  state.wall_seconds += step_seconds;
  row.wall_seconds = state.wall_seconds;

  const bool champion_rule =
      state.settings.elite_scores == EliteScores::accumulate && population.trial_counts.size() == size;
  if (champion_rule) {
    const Eigen::Index champion = champion_of(population);
    const Genome genome = population.genomes.row(champion).transpose();
    if (state.best_generation < 0 || genome != state.best_genome) state.best_generation = state.generation;
    state.best_genome = genome;
    state.best_fitness = population.fitness(champion);
  } else if (state.best_generation < 0 || row.best > state.best_fitness) {
    state.best_fitness = row.best;
    state.best_genome = row.best_genome;
    state.best_generation = state.generation;
  }
  state.history.push_back(std::move(row));
  ++state.generation;
}

StopReason stop_reason_of(const GaState& state, double session_seconds) {
  const GaSettings& settings = state.settings;
  if (state.generation >= settings.generations) return StopReason::generations;
  if (state.best_generation >= 0) {
    if (settings.target_fitness && state.best_fitness >= *settings.target_fitness) return StopReason::target_fitness;
    // Generations completed since the best was found (the best's own excluded).
    if (settings.stall_generations > 0 && state.generation - 1 - state.best_generation >= settings.stall_generations)
      return StopReason::stalled;
  }
  if (settings.wall_time_limit > 0.0 && session_seconds >= settings.wall_time_limit) return StopReason::wall_time;
  return StopReason::none;
}

StopReason GeneticAlgorithm::stop_reason() const {
  // Only the wall-time criterion reads the clock, and only when it is set.
  const double session = state_.settings.wall_time_limit > 0.0
                             ? std::chrono::duration<double>(std::chrono::steady_clock::now() - session_start_).count()
                             : 0.0;
  return stop_reason_of(state_, session);
}

StopReason GeneticAlgorithm::run(Problem& problem, const std::function<bool(const GaState&)>& after_generation) {
  for (;;) {
    const StopReason reason = stop_reason();
    if (reason != StopReason::none) return reason;
    step(problem);
    if (after_generation && !after_generation(state_)) return StopReason::requested;
  }
}

RandomSearch::RandomSearch(GaState state)
    : state_(std::move(state)), session_start_(std::chrono::steady_clock::now()) {}

void RandomSearch::step(Problem& problem) {
  const auto started = std::chrono::steady_clock::now();
  const GenomeSpec& spec = problem.spec();
  if (state_.generation == 0 && state_.gene_names.empty()) state_.gene_names = spec.names();
  if (spec.names() != state_.gene_names)
    throw ProblemError(fmt::format("{}: its genes do not match the run's genes (a different problem?)", problem.name()));
  Population& population = state_.population;
  population.genomes.resize(state_.settings.population, spec.size());
  Genome genome(spec.size());
  for (Eigen::Index i = 0; i < population.genomes.rows(); ++i) {
    draw_initial(spec, state_.settings.encoding, state_.random, genome);
    population.genomes.row(i) = genome.transpose();
  }
  population.step_sizes.resize(0);
  population.trial_counts.resize(0);
  state_.trial_seeds.resize(static_cast<std::size_t>(state_.settings.trials));
  for (auto& seed : state_.trial_seeds) seed = state_.random.next();
  evaluate_checked(problem, population.genomes, state_.trial_seeds, population.trial_scores);
  mean_fitness(population.trial_scores, population.fitness);
  state_.evaluations += population.size() * static_cast<std::int64_t>(state_.trial_seeds.size());
  record_generation(state_, spec, std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
}

StopReason RandomSearch::run(Problem& problem, const std::function<bool(const GaState&)>& after_generation) {
  for (;;) {
    const double session = std::chrono::duration<double>(std::chrono::steady_clock::now() - session_start_).count();
    const StopReason reason = stop_reason_of(state_, session);
    if (reason != StopReason::none) return reason;
    step(problem);
    if (after_generation && !after_generation(state_)) return StopReason::requested;
  }
}

}  // namespace forage::ga
