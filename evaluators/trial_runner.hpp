#pragma once
// Parallel back-ends for independent simulation trials. Every task's result
// lands at its own index, so results are bit-identical whatever the number of
// threads (or, with MPI, ranks) and whatever order the tasks finish in.
#include <cstdint>
#include <functional>
#include <vector>

#include "core/interruption.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"
#include "sim/trial.hpp"

namespace forage::evaluators {

struct TrialTask {
  const sim::Strategy* strategy;  // not owned; outlives the run
  sim::Distribution distribution;
  std::uint64_t seed;
};

// Thrown by TrialRunner::run when a SIGINT/SIGTERM abandoned the batch: the
// tasks that had finished, each at its index (done[i] != 0), so a caller can
// keep them.
class TrialsInterrupted : public Interrupted {
 public:
  TrialsInterrupted(std::vector<sim::RunResult> results_, std::vector<char> done_)
      : results(std::move(results_)), done(std::move(done_)) {}
  std::vector<sim::RunResult> results;
  std::vector<char> done;
};

class TrialRunner {
 public:
  virtual ~TrialRunner() = default;
  // `on_task_done` is called once per finished task (from any thread). After
  // a signal the batch is abandoned within about a second: TrialsInterrupted.
  virtual std::vector<sim::RunResult> run(const sim::Scenario& scenario, const std::vector<TrialTask>& tasks,
                                          const std::function<void()>& on_task_done = {}) = 0;
  virtual int workers() const = 0;
};

// OpenMP on this machine; threads <= 0 means every core.
class OpenMpTrialRunner : public TrialRunner {
 public:
  explicit OpenMpTrialRunner(int threads);
  std::vector<sim::RunResult> run(const sim::Scenario& scenario, const std::vector<TrialTask>& tasks,
                                  const std::function<void()>& on_task_done = {}) override;
  int workers() const override { return threads_; }

 private:
  int threads_;
};

}  // namespace forage::evaluators
