#include "evaluators/trial_runner.hpp"

#include <omp.h>

#include <algorithm>
#include <exception>
#include <mutex>

namespace forage::evaluators {

OpenMpTrialRunner::OpenMpTrialRunner(int threads) : threads_(threads > 0 ? threads : omp_get_num_procs()) {}

std::vector<sim::RunResult> OpenMpTrialRunner::run(const sim::Scenario& scenario,
                                                   const std::vector<TrialTask>& tasks,
                                                   const std::function<void()>& on_task_done) {
  std::vector<sim::RunResult> results(tasks.size());
  std::vector<char> done(tasks.size(), 0);
  const auto count = static_cast<std::int64_t>(tasks.size());
  // An exception must not leave an OpenMP region: keep the first, rethrow after.
  std::exception_ptr failure;
  std::mutex failure_mutex;
  // Dynamic scheduling: trials differ in length (a swarm can finish early).
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads_)
  for (std::int64_t index = 0; index < count; ++index) {
    if (interrupt_requested()) continue;  // abandoned: the loop drains without starting more
    try {
      const TrialTask& task = tasks[static_cast<std::size_t>(index)];
      results[static_cast<std::size_t>(index)] =
          sim::run_trial(scenario, *task.strategy, task.distribution, task.seed);
      done[static_cast<std::size_t>(index)] = 1;
      if (on_task_done) on_task_done();
    } catch (const Interrupted&) {
      // Every other trial notices the same signal; the finished ones are kept.
    } catch (...) {
      std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  if (std::find(done.begin(), done.end(), 0) != done.end()) throw TrialsInterrupted(std::move(results), std::move(done));
  return results;
}

}  // namespace forage::evaluators
