#pragma once
// The generational GA. Everything a run needs to continue lives in GaState
// (an explicit value: save it, load it, step it); GeneticAlgorithm only adds
// reusable scratch memory and the wall clock, neither of which can change a
// result.
//
// One generation (step):
//   1. make the genomes: the initial draw for generation 0, otherwise breed
//      from the evaluated population (elites first, unchanged; then children
//      of two tournament winners, crossed over and mutated);
//   2. draw this generation's trial seeds from the GA's Random (fresh every
//      generation, shared by every genome: common random numbers);
//   3. evaluate every genome on every seed, elites included, so a lucky score
//      does not outlive its generation; with adaptive trials, race them instead
//      (every genome on the first seeds, the fitter half on more, until the
//      survivors have run every seed; only survivors become parents or elites);
//   4. record the history row and update the best so far.
// Given the same settings (seed included), the sequence of populations, seeds,
// scores and history (except its wall-clock columns) is bit-identical.
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/random.hpp"
#include "ga/genome.hpp"
#include "ga/problem.hpp"
#include "ga/settings.hpp"

namespace forage::ga {

struct HistoryRow {
  int generation = 0;                   // 0-based
  double best = 0.0;                    // best fitness of the generation
  double mean = 0.0;                    // mean fitness
  double sd = 0.0;                      // sample SD of fitness (n - 1)
  double diversity = 0.0;               // mean over genes of (population SD of the gene / gene range)
  std::int64_t evaluations = 0;         // (genome, trial) evaluations so far, cumulative
  double evaluations_per_second = 0.0;  // this generation's rate (wall clock)
  double wall_seconds = 0.0;            // wall time of the run so far, cumulative across resumes
  Genome best_genome;                   // the generation's fittest genome (first on ties)

  bool operator==(const HistoryRow&) const = default;
};

enum class StopReason { none, generations, target_fitness, stalled, wall_time, requested };
const char* describe(StopReason reason);

// Best, mean, SD (n - 1) of fitness, diversity (per gene the population SD
// over the gene's range, averaged) and the best genome of an evaluated
// population; the caller fills generation, evaluations and times.
HistoryRow population_statistics(const Population& population, const GenomeSpec& spec);

struct GaState {
  GaSettings settings;
  // Caller's extra configuration, as canonical "key: value" lines (for
  // example the scenario and distribution); compared on resume with the GA
  // settings, see config_text().
  std::string context;
  std::vector<std::string> gene_names;  // set at the first step; checked at every later one
  int generation = 0;                   // generations completed
  Population population;                // the last evaluated generation (empty before the first step)
  std::vector<std::uint64_t> trial_seeds;  // the seeds that population was evaluated on
  Random random;                        // the GA's stream: initial draw, seeds, selection, variation
  std::vector<HistoryRow> history;      // one row per completed generation
  // The run's result. Normally the best so far: the highest generation
  // fitness ever seen. With elite_scores: accumulate it is the champion: the
  // fittest individual of the last generation among those scored in more
  // than one generation (by the mean of all their trials), so a lucky single
  // score never becomes the result; it can go down as evidence accumulates.
  Genome best_genome;
  double best_fitness = 0.0;            // meaningful once generation > 0
  int best_generation = -1;             // generation that found it (the champion: became it); -1: none yet
  std::int64_t evaluations = 0;         // cumulative
  double wall_seconds = 0.0;            // cumulative, all sessions
  // An external optimiser's own state (for example a pagmo algorithm and
  // population), as opaque bytes it wrote after the last generation; empty for
  // the GA. Saved in the checkpoint so such a run resumes bit for bit.
  std::string optimizer_state;

  // A fresh run: Random seeded from settings.seed, nothing evaluated.
  static GaState start(const GaSettings& settings, std::string context = {});
};

// Why a run in `state` should stop now (none = go on); `session_seconds` is
// the wall time of this session, for the wall-time limit.
StopReason stop_reason_of(const GaState& state, double session_seconds);

// One initial genome: by each gene's InitialDraw (encoding natural) or
// uniformly in the search coordinates (encoding scaled).
void draw_initial(const GenomeSpec& spec, Encoding encoding, Random& random, Eigen::Ref<Genome> genome);
// The same draw in the encoding's search coordinates (scaled: GenomeSpec::to_unit's
// [0, 1]; natural: the genes' own values); draw_initial() is from_unit() of it,
// so an optimiser searching those coordinates starts from the GA's genomes exactly.
void draw_initial_coordinates(const GenomeSpec& spec, Encoding encoding, Random& random,
                              Eigen::Ref<Genome> coordinates);

// The (genome, trial) evaluations of one GA generation: population x trials,
// or with adaptive trials the sum over the race's rounds (the same every
// generation: the round sizes depend only on the settings).
std::int64_t evaluations_per_generation(const GaSettings& settings);

// Appends the history row of the just-evaluated state.population (its
// statistics, counters and times), updates the best-so-far record and counts
// the generation. Shared by the GA and random search.
void record_generation(GaState& state, const GenomeSpec& spec, double step_seconds);

// The whole configuration of a run as "key: value" lines: the canonical GA
// settings then the context. Two runs with equal config texts are the same
// experiment.
std::string config_text(const GaState& state);

class GeneticAlgorithm {
 public:
  explicit GeneticAlgorithm(GaState state);

  const GaState& state() const { return state_; }
  // Raise or lower the generation count (forage resume --generations G).
  void set_generation_limit(int generations) { state_.settings.generations = generations; }

  // Runs one generation on `problem` (see the file comment).
  void step(Problem& problem);

  // Why the run should stop now, checked between generations; none = go on.
  // Only the wall-time criterion reads the clock, and it never changes a
  // result, only how many generations are run.
  StopReason stop_reason() const;

  // Steps until stop_reason() says stop. After each generation calls
  // `after_generation(state)` (checkpoint, progress); if it returns false
  // the run stops with StopReason::requested (for example on SIGINT).
  StopReason run(Problem& problem, const std::function<bool(const GaState&)>& after_generation = {});

 private:
  void breed(const GenomeSpec& spec);
  void make_child(const GenomeSpec& spec, const GenomeSpec& search_spec, Eigen::Index row);
  void race(Problem& problem);
  void score_racers(Eigen::Index trials_run);
  void halve_racers();

  GaState state_;
  std::chrono::steady_clock::time_point session_start_;
  // Scratch, reused between generations.
  Eigen::MatrixXd next_genomes_;
  Eigen::VectorXd next_step_sizes_;
  Eigen::VectorXd carried_fitness_, carried_counts_;  // the elites' accumulated scores, rows 0..elites-1
  std::vector<Eigen::Index> order_;
  std::vector<Eigen::Index> pool_;    // the parents' rows that finished their race
  Eigen::VectorXd pool_fitness_;      // their fitness, in pool_ order
  std::vector<Eigen::Index> racers_;  // the rows still in this generation's race
  Eigen::MatrixXd round_genomes_, round_scores_;
  Genome parent_a_, parent_b_, child_;
};

// Random search: every generation draws `population` fresh genomes (the GA's
// initial draw, so the same prior as the GA's encoding) and evaluates them on
// fresh common trial seeds; the result is the best so far. The baseline the GA
// must beat. Same state, history, checkpoint and stop criteria as the GA.
class RandomSearch {
 public:
  explicit RandomSearch(GaState state);
  const GaState& state() const { return state_; }
  void step(Problem& problem);
  StopReason run(Problem& problem, const std::function<bool(const GaState&)>& after_generation = {});

 private:
  GaState state_;
  std::chrono::steady_clock::time_point session_start_;
};

}  // namespace forage::ga
