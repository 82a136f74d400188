#pragma once
// Timing of the trial back-ends, for the MPI scaling and overhead figures
// (docs/cluster.md). `forage_mpi_benchmark` runs it under mpirun.
#include <string>

#include "evaluators/trial_runner.hpp"

namespace forage::evaluators {

struct TrialBatchTiming {
  int trials = 0;
  int workers = 0;        // runner.workers(): threads over all ranks
  double seconds = 0.0;   // best of the repeats, wall clock
  double per_trial_ms = 0.0;
  std::uint64_t result_hash = 0;  // of every delivery hash, to check back-ends agree
};

// Runs `trials` trials of CPFA_u-like default parameters on `scenario` and
// `distribution` through `runner`, `repeats` times; the fastest time counts.
TrialBatchTiming time_trial_batch(TrialRunner& runner, const sim::Scenario& scenario, sim::Distribution distribution,
                                  int trials, int repeats);

std::string to_json(const TrialBatchTiming& timing);

}  // namespace forage::evaluators
