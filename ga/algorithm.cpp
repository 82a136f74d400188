#include "ga/algorithm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <span>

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
  const Eigen::Index a = pool_[static_cast<std::size_t>(tournament_select(pool_fitness_, settings.tournament, random))];
  const Eigen::Index b = pool_[static_cast<std::size_t>(tournament_select(pool_fitness_, settings.tournament, random))];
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
  // The parent pool: the individuals that finished the last generation's race
  // (all of them without adaptive trials), in row order.
  pool_.clear();
  for (Eigen::Index i = 0; i < parents.size(); ++i)
    if (parents.fully_evaluated(i)) pool_.push_back(i);
  pool_fitness_.resize(static_cast<Eigen::Index>(pool_.size()));
  for (std::size_t p = 0; p < pool_.size(); ++p) pool_fitness_(static_cast<Eigen::Index>(p)) = parents.fitness(pool_[p]);
  fittest_first(pool_fitness_, order_);
  const auto elites = std::min<Eigen::Index>(settings.elites, pool_fitness_.size());
  carried_fitness_.resize(elites);
  carried_counts_.resize(elites);
  for (Eigen::Index i = 0; i < elites; ++i) {
    const Eigen::Index parent = pool_[static_cast<std::size_t>(order_[static_cast<std::size_t>(i)])];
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

namespace {

// The racers kept after a round of `racing`: the fitter half, at least max(elites, 2).
std::size_t survivors_of(std::size_t racing, const GaSettings& settings) {
  return std::min(racing, std::max((racing + 1) / 2, static_cast<std::size_t>(std::max(settings.elites, 2))));
}

}  // namespace

// Fitness of the `racers` after their first `trials_run` trials: the mean of
// those (summed in trial order); with elite_scores: accumulate an elite's is the
// mean of all its trials, its earlier ones (carried) and this generation's.
void GeneticAlgorithm::score_racers(Eigen::Index trials_run) {
  Population& population = state_.population;
  const bool accumulate = state_.settings.elite_scores == EliteScores::accumulate;
  const auto run = static_cast<double>(trials_run);
  for (const Eigen::Index i : racers_) {
    double sum = 0.0;
    for (Eigen::Index t = 0; t < trials_run; ++t) sum += population.trial_scores(i, t);
    population.fitness(i) = sum / run;
    population.trial_counts(i) = run;
    if (accumulate && i < carried_counts_.size()) {
      const double count = carried_counts_(i) + run;
      population.fitness(i) = (carried_fitness_(i) * carried_counts_(i) + population.fitness(i) * run) / count;
      population.trial_counts(i) = count;
    }
  }
}

// Keeps the fitter half of the racers (at least max(elites, 2); fitness, then
// row, decides), in row order.
void GeneticAlgorithm::halve_racers() {
  const std::size_t keep = survivors_of(racers_.size(), state_.settings);
  if (keep >= racers_.size()) return;
  const Eigen::VectorXd& fitness = state_.population.fitness;
  std::stable_sort(racers_.begin(), racers_.end(),
                   [&](Eigen::Index a, Eigen::Index b) { return fitness(a) > fitness(b); });
  racers_.resize(keep);
  std::sort(racers_.begin(), racers_.end());
}

std::int64_t evaluations_per_generation(const GaSettings& settings) {
  auto racing = static_cast<std::size_t>(settings.population);
  std::int64_t done = 0, next = settings.adaptive_trials > 0 ? settings.adaptive_trials : settings.trials, total = 0;
  for (;;) {
    total += static_cast<std::int64_t>(racing) * (next - done);
    done = next;
    if (done >= settings.trials) return total;
    racing = survivors_of(racing, settings);
    next = std::min<std::int64_t>(settings.trials, 2 * done);
  }
}

// Runs the generation's race (see GaSettings::adaptive_trials): every genome
// on the first seeds, then the fitter half on twice as many, until every
// racer left has run every seed. Without adaptive trials: one round, every
// genome on every seed. Seeds are always taken in order, so every genome's
// trials are a prefix of the same common seeds.
void GeneticAlgorithm::race(Problem& problem) {
  Population& population = state_.population;
  const Eigen::Index size = population.size();
  const auto trials = static_cast<Eigen::Index>(state_.trial_seeds.size());
  population.trial_scores.setConstant(size, trials, std::numeric_limits<double>::quiet_NaN());
  population.fitness.setZero(size);
  population.trial_counts.setZero(size);
  racers_.resize(static_cast<std::size_t>(size));
  std::iota(racers_.begin(), racers_.end(), Eigen::Index{0});
  const int first = state_.settings.adaptive_trials;
  Eigen::Index done = 0;
  Eigen::Index next = first > 0 ? first : trials;
  for (;;) {
    const auto count = static_cast<Eigen::Index>(racers_.size());
    round_genomes_.resize(count, population.genomes.cols());
    for (Eigen::Index r = 0; r < count; ++r) round_genomes_.row(r) = population.genomes.row(racers_[static_cast<std::size_t>(r)]);
    const std::span<const std::uint64_t> seeds(state_.trial_seeds.data() + done, static_cast<std::size_t>(next - done));
    evaluate_checked(problem, round_genomes_, seeds, round_scores_);
    for (Eigen::Index r = 0; r < count; ++r)
      population.trial_scores.block(racers_[static_cast<std::size_t>(r)], done, 1, next - done) = round_scores_.row(r);
    state_.evaluations += count * (next - done);
    done = next;
    score_racers(done);
    if (done == trials) return;
    halve_racers();
    next = std::min(trials, 2 * done);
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

  race(problem);

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  record_generation(state_, spec, seconds);
}

HistoryRow population_statistics(const Population& population, const GenomeSpec& spec) {
  const Eigen::Index size = population.size();
  const Eigen::VectorXd& fitness = population.fitness;
  HistoryRow row;
  // The best is among the individuals run on every trial (with adaptive
  // trials a dropped one's short mean can be lucky); the mean and SD are over all.
  Eigen::Index best = -1;
  double sum = 0.0;
  for (Eigen::Index i = 0; i < size; ++i) {
    sum += fitness(i);
    if (population.fully_evaluated(i) && (best < 0 || fitness(i) > fitness(best))) best = i;
  }
  if (best < 0) best = 0;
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
// run on every trial of this generation and scored in an earlier one too, or
// the fittest of those run on every trial when there are none yet.
Eigen::Index champion_of(const Population& population) {
  const auto trials = static_cast<double>(population.trial_scores.cols());
  const auto fittest = [&](bool earlier_scores) {
    Eigen::Index champion = -1;
    for (Eigen::Index i = 0; i < population.size(); ++i)
      if (population.fully_evaluated(i) && (!earlier_scores || population.trial_counts(i) > trials) &&
          (champion < 0 || population.fitness(i) > population.fitness(champion)))
        champion = i;
    return champion;
  };
  const Eigen::Index champion = fittest(true);
  return champion >= 0 ? champion : fittest(false);
}

}  // namespace

void record_generation(GaState& state, const GenomeSpec& spec, double step_seconds) {
  const Population& population = state.population;
  const Eigen::Index size = population.size();
  HistoryRow row = population_statistics(population, spec);
  row.generation = state.generation;

  row.evaluations = state.evaluations;
  const double generation_evaluations =
      static_cast<double>(state.evaluations - (state.history.empty() ? 0 : state.history.back().evaluations));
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
