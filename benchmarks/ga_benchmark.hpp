#pragma once
// The GA benchmark (for `forage bench`): a few CPFA generations measured at
// several thread counts, the GA's own overhead, and a projection of a
// paper-scale evolution (population 100 x 100 generations x 8 trials).
//
// Every thread count runs the same generations from the same seed (same
// genomes, same seeds, bit-identical scores), so the times compare equal work.
// "Simulation time" is the wall time inside the trial runner (the simulations
// and their parallel scheduling); "GA overhead" is everything else in a
// generation (breeding, seeds, bookkeeping, history), as a share of it.
// Writing checkpoints and pictures is not part of a generation here.
#include <cstdint>
#include <functional>
#include <vector>

#include "sim/scenario.hpp"

namespace forage::evaluators {

struct GaBenchmarkSettings {
  sim::Scenario scenario = sim::default_scenario();
  sim::Distribution distribution = sim::Distribution::uniform;
  int population = 100;
  int trials = 8;
  int generations = 2;               // measured per thread count (generation 0 is the random initial draw)
  std::vector<int> threads{1, 2};    // thread counts to measure, in order
  std::uint64_t seed = 1;
  // What to project to.
  int paper_population = 100;
  int paper_generations = 100;
  int paper_trials = 8;
};

struct GaBenchmarkFigure {
  int threads = 0;
  int generations = 0;
  double seconds_per_generation = 0.0;             // mean over the measured generations
  double simulation_seconds_per_generation = 0.0;  // inside the trial runner
  double overhead_share = 0.0;                     // (generation - simulation) / generation
  double trials_per_second = 0.0;
};

struct GaBenchmarkResult {
  std::vector<GaBenchmarkFigure> figures;  // one per thread count, in settings order
  double speedup = 0.0;                    // figures.front() time / figures.back() time
  int projected_threads = 0;               // figures.back().threads
  // figures.back() seconds per generation, scaled by the paper's trials per
  // generation over the measured ones, times paper_generations.
  double projected_paper_seconds = 0.0;
};

// The trials the measurements run: population x trials x generations per thread count.
std::int64_t ga_benchmark_trials(const GaBenchmarkSettings& settings);

// Runs the measurements (expensive: ga_benchmark_trials simulations).
// `on_figure` is called as each is done, `on_trial_done` after every trial,
// from any worker thread (progress bars).
GaBenchmarkResult run_ga_benchmark(const GaBenchmarkSettings& settings,
                                   const std::function<void(const GaBenchmarkFigure&)>& on_figure = {},
                                   const std::function<void()>& on_trial_done = {});

}  // namespace forage::evaluators
