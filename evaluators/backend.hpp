#pragma once
// Chooses the parallel back-end for trials: OpenMP threads on this machine,
// or (under mpirun with several ranks) MPI ranks each running OpenMP threads.
#include <cstdint>
#include <memory>

#include "evaluators/trial_runner.hpp"

namespace forage::evaluators {

// `threads` <= 0: every core of each machine.
std::unique_ptr<TrialRunner> make_trial_runner(int threads);

// The memory limit: FORAGE_MEMORY_LIMIT (bytes, or with a K, M or G suffix,
// powers of 1024) or, unset, 80% of this machine's physical memory. A
// malformed value is an InputError.
std::int64_t memory_limit_bytes();
// Refuses (InputError, exit 2, with the figures) a scenario whose trials, one
// per worker thread of this process, would need more than the limit; called
// before any trial allocates. A comparison also counts the `stored_results`
// it keeps (its plan's trials), so a huge --runs is refused before its plan is
// written.
void check_memory_budget(const sim::Scenario& scenario, int threads, std::int64_t stored_results = 0);

}  // namespace forage::evaluators
