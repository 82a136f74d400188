#pragma once
// Chooses the parallel back-end for trials: OpenMP threads on this machine,
// or (under mpirun with several ranks) MPI ranks each running OpenMP threads.
#include <memory>

#include "evaluators/trial_runner.hpp"

namespace forage::evaluators {

// `threads` <= 0: every core of each machine.
std::unique_ptr<TrialRunner> make_trial_runner(int threads);

}  // namespace forage::evaluators
