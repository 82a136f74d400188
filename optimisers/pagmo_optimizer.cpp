// pagmo2's algorithms as optimisers of a ga::Problem, with their state saved for a bit-identical resume.
#include "optimisers/pagmo_optimizer.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <sstream>

#include <fmt/format.h>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/de1220.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/s11n.hpp>

#include "core/input_error.hpp"
#include "core/random.hpp"

namespace forage::evaluators {

// What the pagmo problem shares with the run: the forage problem, this
// generation's trial seeds and the trial scores of every genome scored on
// them. Not part of pagmo's state (it is rebuilt after a resume).
struct PagmoBatchContext {
  ga::Problem* problem = nullptr;
  // The coordinates pagmo searches: the genes' own values (natural), or
  // GenomeSpec::to_unit's [0, 1] (scaled), as the GA's encoding setting says.
  bool scaled = false;
  std::vector<std::uint64_t> seeds;
  std::map<std::vector<double>, Eigen::VectorXd> scores;  // genome (exact bits) -> its trial scores
  std::int64_t genomes_evaluated = 0;                      // in the current generation
  Eigen::MatrixXd genomes, trial_scores;                   // scratch

  // A new generation: fresh trial seeds from the run's stream (as the GA draws them).
  void start_generation(Random& random, int trials) {
    seeds.resize(static_cast<std::size_t>(trials));
    for (auto& seed : seeds) seed = random.next();
    scores.clear();
    genomes_evaluated = 0;
  }

  // Gene `gene`'s value at pagmo's coordinate, clamped into the bounds first
  // (pagmo's algorithms may step a rounding error outside them).
  double gene_value(Eigen::Index gene, double coordinate) const {
    const ga::GenomeSpec& spec = problem->spec();
    if (scaled) return spec.from_unit(gene, std::clamp(coordinate, 0.0, 1.0));
    return std::clamp(coordinate, spec.low()(gene), spec.high()(gene));
  }

  // Mean trial score of each of the `count` genomes in `flat` (genome after
  // genome, in pagmo's coordinates), scored as one batch.
  std::vector<double> mean_scores(const std::vector<double>& flat, std::size_t count) {
    const ga::GenomeSpec& spec = problem->spec();
    const auto genes = static_cast<std::size_t>(spec.size());
    genomes.resize(static_cast<Eigen::Index>(count), spec.size());
    for (std::size_t i = 0; i < count; ++i)
      for (std::size_t g = 0; g < genes; ++g) {
        const auto gene = static_cast<Eigen::Index>(g);
        genomes(static_cast<Eigen::Index>(i), gene) = gene_value(gene, flat[i * genes + g]);
      }
    ga::evaluate_checked(*problem, genomes, seeds, trial_scores);
    Eigen::VectorXd fitness;
    ga::mean_fitness(trial_scores, fitness);
    genomes_evaluated += static_cast<std::int64_t>(count);
    for (std::size_t i = 0; i < count; ++i)
      scores[std::vector<double>(flat.begin() + static_cast<std::ptrdiff_t>(i * genes),
                                 flat.begin() + static_cast<std::ptrdiff_t>((i + 1) * genes))] =
          trial_scores.row(static_cast<Eigen::Index>(i)).transpose();
    return {fitness.data(), fitness.data() + fitness.size()};
  }
};

// The user-defined problem pagmo sees: deterministic within a generation (the
// run changes the seeds between generations). Its bounds are serialised with
// the population; the context is attached after construction and loading.
struct PagmoProblem {
  PagmoBatchContext* context = nullptr;
  std::vector<double> low, high;

  pagmo::vector_double fitness(const pagmo::vector_double& genome) const {
    return {-context->mean_scores(genome, 1)[0]};
  }
  bool has_batch_fitness() const { return true; }
  pagmo::vector_double batch_fitness(const pagmo::vector_double& genomes) const {
    std::vector<double> scores = context->mean_scores(genomes, genomes.size() / low.size());
    for (double& score : scores) score = -score;  // pagmo minimises
    return scores;
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {low, high}; }
  std::string get_name() const { return "forage problem"; }

  template <typename Archive>
  void serialize(Archive& archive, unsigned) {
    archive & low;
    archive & high;
  }
};

// A batch evaluator for the algorithms that take one (pso_gen): the whole
// generation through the problem's batch fitness.
struct PagmoBatchEvaluator {
  pagmo::vector_double operator()(const pagmo::problem& problem, const pagmo::vector_double& genomes) const {
    return problem.extract<PagmoProblem>()->batch_fitness(genomes);
  }
  std::string get_name() const { return "forage batch evaluator"; }
  template <typename Archive>
  void serialize(Archive&, unsigned) {}
};

}  // namespace forage::evaluators

PAGMO_S11N_PROBLEM_EXPORT(forage::evaluators::PagmoProblem)
PAGMO_S11N_BFE_EXPORT(forage::evaluators::PagmoBatchEvaluator)

namespace forage::evaluators {

namespace {

// One generation per evolve() call, tolerance stops off, adaptive memory kept
// where pagmo 2.18 serialises it (CMA-ES, xNES, SADE). DE 1220's adapted
// variants and pso_gen's velocities are not in its archives, so they run
// without memory (each generation starts from the population), which keeps a
// resumed run exact. `batch`: give pso_gen the forage batch evaluator.
pagmo::algorithm make_algorithm(const std::string& name, unsigned seed, bool batch = true) {
  if (name == "cmaes") return pagmo::algorithm(pagmo::cmaes(1, -1, -1, -1, -1, 0.5, 0.0, 0.0, true, true, seed));
  if (name == "xnes") return pagmo::algorithm(pagmo::xnes(1, -1, -1, -1, -1, 0.0, 0.0, true, true, seed));
  if (name == "sade") return pagmo::algorithm(pagmo::sade(1, 2, 1, 0.0, 0.0, true, seed));
  if (name == "de1220")
    return pagmo::algorithm(pagmo::de1220(1, pagmo::de1220_statics<void>::allowed_variants, 1, 0.0, 0.0, false, seed));
  if (name == "de") return pagmo::algorithm(pagmo::de(1, 0.8, 0.9, 2, 0.0, 0.0, seed));
  if (name == "pso_gen") {
    pagmo::pso_gen algorithm(1, 0.7298, 2.05, 2.05, 0.5, 5, 2, 4, false, seed);
    if (batch) algorithm.set_bfe(pagmo::bfe(PagmoBatchEvaluator{}));
    return pagmo::algorithm(std::move(algorithm));
  }
  if (name == "sga") return pagmo::algorithm(pagmo::sga(1, 0.9, 1.0, 0.02, 1.0, 2, "exponential", "polynomial", "tournament", seed));
  throw InputError("unknown pagmo algorithm " + name);
}

std::string algorithm_list() {
  std::string list;
  for (const auto& name : pagmo_algorithm_names()) list += (list.empty() ? "" : ", ") + name;
  return list;
}

// The algorithm and population as bytes (Boost binary archive).
std::string save_pagmo_state(const pagmo::algorithm& algorithm, const pagmo::population& population) {
  std::ostringstream stream;
  {
    boost::archive::binary_oarchive archive(stream);
    archive << algorithm;
    archive << population;
  }
  return stream.str();
}

void load_pagmo_state(const std::string& bytes, pagmo::algorithm& algorithm, pagmo::population& population) {
  std::istringstream stream(bytes);
  boost::archive::binary_iarchive archive(stream);
  archive >> algorithm;
  archive >> population;
}

void attach(pagmo::population& population, PagmoBatchContext& context) {
  auto* problem = population.get_problem().extract<PagmoProblem>();
  if (!problem) throw std::runtime_error("the saved pagmo population is not of a forage problem");
  problem->context = &context;
}

// CMA-ES and xNES replace the whole population every generation; the others
// compare new genomes with the current ones, which are first re-scored on
// the generation's seeds (so a lucky score does not outlive its generation).
bool replaces_population(const std::string& name) { return name == "cmaes" || name == "xnes"; }

void rescore(pagmo::population& population) {
  const auto size = population.size();
  const auto genes = population.get_problem().get_nx();
  std::vector<double> genomes(size * genes);
  for (std::size_t i = 0; i < size; ++i)
    std::copy(population.get_x()[i].begin(), population.get_x()[i].end(), genomes.begin() + static_cast<std::ptrdiff_t>(i * genes));
  const std::vector<double> fitness = population.get_problem().batch_fitness(genomes);
  for (std::size_t i = 0; i < size; ++i) population.set_xf(i, population.get_x()[i], {fitness[i]});
}

// The forage view of the pagmo population after a generation: genomes,
// fitness (maximised) and each genome's trial scores on this generation's
// seeds (a genome the algorithm kept without re-scoring keeps its score).
void record_population(const pagmo::population& population, const PagmoBatchContext& context, ga::GaState& state) {
  const auto size = static_cast<Eigen::Index>(population.size());
  const auto genes = static_cast<Eigen::Index>(context.problem->spec().size());
  const auto trials = static_cast<Eigen::Index>(context.seeds.size());
  ga::Population& forage_population = state.population;
  forage_population.genomes.resize(size, genes);
  forage_population.fitness.resize(size);
  forage_population.trial_scores.resize(size, trials);
  for (Eigen::Index i = 0; i < size; ++i) {
    const auto& genome = population.get_x()[static_cast<std::size_t>(i)];
    const double fitness = -population.get_f()[static_cast<std::size_t>(i)][0];
    for (Eigen::Index g = 0; g < genes; ++g)
      forage_population.genomes(i, g) = context.gene_value(g, genome[static_cast<std::size_t>(g)]);
    forage_population.fitness(i) = fitness;
    const auto found = context.scores.find(genome);
    if (found != context.scores.end())
      forage_population.trial_scores.row(i) = found->second.transpose();
    else
      forage_population.trial_scores.row(i).setConstant(fitness);
  }
  state.trial_seeds = context.seeds;
}

// History row and best so far, as the GA and the NLopt baselines record them.
void finish_generation(ga::GaState& state, const ga::GenomeSpec& spec, std::int64_t genomes_evaluated,
                       double seconds) {
  state.evaluations += genomes_evaluated * static_cast<std::int64_t>(state.trial_seeds.size());
  state.wall_seconds += seconds;
  ga::HistoryRow row = ga::population_statistics(state.population, spec);
  row.generation = state.generation;
  row.evaluations = state.evaluations;
  row.evaluations_per_second =
      seconds > 0.0 ? static_cast<double>(genomes_evaluated) * static_cast<double>(state.trial_seeds.size()) / seconds
                    : 0.0;
  row.wall_seconds = state.wall_seconds;
  if (state.best_generation < 0 || row.best > state.best_fitness) {
    state.best_fitness = row.best;
    state.best_genome = row.best_genome;
    state.best_generation = state.generation;
  }
  state.history.push_back(std::move(row));
  ++state.generation;
}

// A 32-bit seed for pagmo from forage's 64-bit streams.
unsigned pagmo_seed(std::uint64_t value) { return static_cast<unsigned>(value >> 32); }

}  // namespace

const std::vector<std::string>& pagmo_algorithm_names() {
  static const std::vector<std::string> names{"cmaes", "xnes", "sade", "de1220", "de", "pso_gen", "sga"};
  return names;
}

void check_pagmo_algorithm(const std::string& algorithm, int population, int genes, const std::string& where) {
  const auto& names = pagmo_algorithm_names();
  if (std::find(names.begin(), names.end(), algorithm) == names.end())
    throw InputError(fmt::format("{}: unknown pagmo algorithm '{}'; expected one of {}", where, algorithm,
                                 algorithm_list()));
  // One generation on a stand-in problem of the same shape finds pagmo's own
  // objections (population too small, ...) before anything is written.
  struct StandIn {
    unsigned genes;
    pagmo::vector_double fitness(const pagmo::vector_double& x) const {
      double sum = 0.0;
      for (const double value : x) sum += value * value;
      return {sum};
    }
    std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
      return {pagmo::vector_double(genes, -1.0), pagmo::vector_double(genes, 1.0)};
    }
  };
  try {
    pagmo::population trial(pagmo::problem(StandIn{static_cast<unsigned>(genes)}),
                            static_cast<pagmo::population::size_type>(population), 1u);
    make_algorithm(algorithm, 1u, false).evolve(trial);
  } catch (const std::invalid_argument& error) {
    throw InputError(fmt::format("{} pagmo:{} with population = {}: {}", where, algorithm, population, error.what()));
  }
}

ga::StopReason run_pagmo_optimizer(const std::string& name, ga::Problem& problem, ga::GaState& state,
                                   const std::function<bool(const ga::GaState&)>& after_generation) {
  const ga::GenomeSpec& spec = problem.spec();
  const ga::GaSettings& settings = state.settings;
  if (state.gene_names.empty()) state.gene_names = spec.names();
  PagmoBatchContext context;
  context.problem = &problem;
  context.scaled = settings.encoding == ga::Encoding::scaled;
  const std::int64_t budget = static_cast<std::int64_t>(settings.population) * settings.generations * settings.trials;

  pagmo::algorithm algorithm;
  pagmo::population population;
  if (state.generation == 0) {
    // Generation 0: the GA's initial draw (in the encoding's coordinates), scored as one batch (the GA's generation 0).
    const auto start = std::chrono::steady_clock::now();
    algorithm = make_algorithm(name, pagmo_seed(derive_seed(settings.seed, 1)));
    PagmoProblem udp;
    udp.context = &context;
    if (context.scaled) {
      udp.low.assign(static_cast<std::size_t>(spec.size()), 0.0);
      udp.high.assign(static_cast<std::size_t>(spec.size()), 1.0);
    } else {
      udp.low.assign(spec.low().data(), spec.low().data() + spec.size());
      udp.high.assign(spec.high().data(), spec.high().data() + spec.size());
    }
    population = pagmo::population(pagmo::problem(udp), 0u, pagmo_seed(derive_seed(settings.seed, 2)));
    const auto size = static_cast<std::size_t>(settings.population);
    std::vector<double> genomes(size * static_cast<std::size_t>(spec.size()));
    Eigen::VectorXd genome(spec.size());
    for (std::size_t i = 0; i < size; ++i) {
      ga::draw_initial_coordinates(spec, settings.encoding, state.random, genome);
      std::copy(genome.data(), genome.data() + genome.size(), genomes.begin() + static_cast<std::ptrdiff_t>(i * genome.size()));
    }
    context.start_generation(state.random, settings.trials);  // after the draw, as the GA: the same generation 0
    const std::vector<double> fitness = population.get_problem().batch_fitness(genomes);
    for (std::size_t i = 0; i < size; ++i)
      population.push_back(
          std::vector<double>(genomes.begin() + static_cast<std::ptrdiff_t>(i * genome.size()),
                              genomes.begin() + static_cast<std::ptrdiff_t>((i + 1) * genome.size())),
          {fitness[i]});
    record_population(population, context, state);
    finish_generation(state, spec, context.genomes_evaluated,
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    state.optimizer_state = save_pagmo_state(algorithm, population);
    if (after_generation && !after_generation(state)) return ga::StopReason::requested;
  } else {
    if (state.optimizer_state.empty())
      throw InputError(fmt::format("the checkpoint of this pagmo:{} run holds no pagmo state to resume from", name));
    load_pagmo_state(state.optimizer_state, algorithm, population);
    attach(population, context);
  }

  while (state.evaluations < budget) {
    const auto start = std::chrono::steady_clock::now();
    context.start_generation(state.random, settings.trials);
    if (!replaces_population(name)) rescore(population);
    population = algorithm.evolve(population);
    if (context.genomes_evaluated == 0)  // cannot happen with the tolerance stops off; never loop for ever
      throw std::runtime_error(fmt::format("pagmo:{} scored no genome in generation {}", name, state.generation));
    record_population(population, context, state);
    finish_generation(state, spec, context.genomes_evaluated,
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    state.optimizer_state = save_pagmo_state(algorithm, population);
    if (after_generation && !after_generation(state)) return ga::StopReason::requested;
  }
  return ga::StopReason::generations;
}

}  // namespace forage::evaluators
