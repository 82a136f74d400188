// Timing of the trial back-ends (MPI and OpenMP) for docs/cluster.md's scaling figures.
#include "benchmarks/mpi_benchmark.hpp"

#include <algorithm>
#include <chrono>
#include <limits>

#include <fmt/format.h>

#include "core/random.hpp"

namespace forage::evaluators {

TrialBatchTiming time_trial_batch(TrialRunner& runner, const sim::Scenario& scenario, sim::Distribution distribution,
                                  int trials, int repeats) {
  // Mid-range parameters: searches, returns and pheromones all happen.
  sim::CpfaParameters parameters;
  parameters.probability_of_switching_to_search = 0.5;
  parameters.probability_of_returning_to_nest = 0.01;
  parameters.uninformed_search_variation = 0.3;
  parameters.rate_of_informed_search_decay = 0.1;
  parameters.rate_of_site_fidelity = 5.0;
  parameters.rate_of_laying_pheromone = 5.0;
  parameters.rate_of_pheromone_decay = 0.05;
  const sim::Strategy strategy = parameters;
  std::vector<TrialTask> tasks;
  for (int trial = 0; trial < trials; ++trial)
    tasks.push_back({&strategy, distribution, derive_seed(2024, static_cast<std::uint64_t>(trial))});

  TrialBatchTiming timing;
  timing.trials = trials;
  timing.workers = runner.workers();
  timing.seconds = std::numeric_limits<double>::infinity();
  for (int repeat = 0; repeat < std::max(1, repeats); ++repeat) {
    const auto start = std::chrono::steady_clock::now();
    const auto results = runner.run(scenario, tasks);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    timing.seconds = std::min(timing.seconds, seconds);
    std::uint64_t hash = 0;
    for (const auto& result : results) hash = derive_seed(hash, result.delivery_hash);
    timing.result_hash = hash;
  }
  timing.workers = runner.workers();  // known after the first batch under MPI
  timing.per_trial_ms = 1000.0 * timing.seconds / std::max(1, trials);
  return timing;
}

std::string to_json(const TrialBatchTiming& t) {
  return fmt::format(R"({{"trials":{},"workers":{},"seconds":{:.4f},"per_trial_ms":{:.4f},"result_hash":"{:016x}"}})",
                     t.trials, t.workers, t.seconds, t.per_trial_ms, t.result_hash);
}

}  // namespace forage::evaluators
