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

std::string trials_to_csv(const std::vector<std::uint64_t>& seeds, const std::vector<sim::RunResult>& results) {
  std::string csv =
      "trial,seed,delivered,deliveries_per_minute,collisions,pheromones_laid,site_fidelity_returns,distance_driven,"
      "uniform_strategy_choices,clustered_strategy_choices,initially_isolated_resources,initial_resources,"
      "placed_distribution\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const sim::RunResult& r = results[i];
    csv += fmt::format("{},{},{},{:.4f},{},{},{},{:.3f},{},{},{},{},{}\n", i, seeds[i], r.resources_delivered,
                       r.deliveries_per_minute, r.collisions, r.pheromones_laid, r.site_fidelity_returns,
                       r.distance_driven, r.uniform_strategy_choices, r.clustered_strategy_choices,
                       r.initially_isolated_resources, r.initial_resources, r.placed_distribution);
  }
  return csv;
}

}  // namespace forage::evaluators
