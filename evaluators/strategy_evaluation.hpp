#pragma once
// `forage evaluate`: a strategy's independent trials on one distribution.
#include <cstdint>
#include <string>
#include <vector>

#include "evaluators/trial_runner.hpp"

namespace forage::evaluators {

// Trial t of a run with base `seed` uses derive_seed(seed, t): the same seed
// gives the same placements and the same results at any thread count.
std::vector<std::uint64_t> trial_seeds(std::uint64_t seed, int trials);

std::vector<sim::RunResult> evaluate_strategy(const sim::Scenario& scenario, const sim::Strategy& strategy,
                                              sim::Distribution distribution, int trials, std::uint64_t seed,
                                              TrialRunner& runner, const std::function<void()>& on_trial_done = {});

}  // namespace forage::evaluators
