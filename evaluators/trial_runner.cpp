#include "evaluators/trial_runner.hpp"

#include <omp.h>

#include <exception>
#include <mutex>

namespace forage::evaluators {

OpenMpTrialRunner::OpenMpTrialRunner(int threads) : threads_(threads > 0 ? threads : omp_get_num_procs()) {}

std::vector<sim::RunResult> OpenMpTrialRunner::run(const sim::Scenario& scenario,
                                                   const std::vector<TrialTask>& tasks,
                                                   const std::function<void()>& on_task_done) {
  std::vector<sim::RunResult> results(tasks.size());
  const auto count = static_cast<std::int64_t>(tasks.size());
  // An exception must not leave an OpenMP region: keep the first, rethrow after.
  std::exception_ptr failure;
  std::mutex failure_mutex;
  // Dynamic scheduling: trials differ in length (a swarm can finish early).
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads_)
  for (std::int64_t index = 0; index < count; ++index) {
    try {
      const TrialTask& task = tasks[static_cast<std::size_t>(index)];
      results[static_cast<std::size_t>(index)] =
          sim::run_trial(scenario, *task.strategy, task.distribution, task.seed);
      if (on_task_done) on_task_done();
    } catch (...) {
      std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  return results;
}

}  // namespace forage::evaluators
