#include "evaluators/strategy_evaluation.hpp"

#include <fmt/format.h>

#include "core/random.hpp"

namespace forage::evaluators {

std::vector<std::uint64_t> trial_seeds(std::uint64_t seed, int trials) {
  std::vector<std::uint64_t> seeds;
  for (int trial = 0; trial < trials; ++trial) seeds.push_back(derive_seed(seed, static_cast<std::uint64_t>(trial)));
  return seeds;
}

std::vector<sim::RunResult> evaluate_strategy(const sim::Scenario& scenario, const sim::Strategy& strategy,
                                              sim::Distribution distribution, int trials, std::uint64_t seed,
                                              TrialRunner& runner, const std::function<void()>& on_trial_done) {
  std::vector<TrialTask> tasks;
  for (const std::uint64_t trial_seed : trial_seeds(seed, trials)) tasks.push_back({&strategy, distribution, trial_seed});
  return runner.run(scenario, tasks, on_trial_done);
}

}  // namespace forage::evaluators
