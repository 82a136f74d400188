#pragma once
// One simulated run, start to end: the entry point for evaluators and tools.
#include <cstdint>
#include <functional>
#include <vector>

#include "sim/scenario.hpp"
#include "sim/strategy.hpp"

namespace forage::sim {

// A run's result. A run is a pure function of (scenario, strategy,
// distribution, seed): the same inputs give these numbers bit for bit.
struct RunResult {
  int resources_delivered = 0;
  double deliveries_per_minute = 0.0;
  int collisions = 0;             // obstacle-avoidance manoeuvres begun
  int pheromones_laid = 0;
  int site_fidelity_returns = 0;  // departures back to the robot's own site
  double distance_driven = 0.0;   // metres, whole swarm
  int uniform_strategy_choices = 0;    // ADMA decisions that chose CPFA_u
  int clustered_strategy_choices = 0;  // ADMA decisions that chose CPFA_c
  int initially_isolated_resources = 0;  // no other resource within the survey radius at the start
  int initial_resources = 0;
  const char* placed_distribution = "";  // the basic distribution used first (jumble, mystery: the draw)
  std::uint64_t delivery_hash = 0;  // hash of every (tick, robot) delivery, for determinism checks
  // Cumulative resources delivered at the end of each simulated minute (the
  // last entry at the end of the run, also when the duration is not whole minutes).
  std::vector<int> delivered_by_minute;
};

// Placements depend on (scenario, distribution, seed) only, so two strategies
// run with the same seed see the same resources. Throws forage::Interrupted
// (abandoning the run) soon after a SIGINT/SIGTERM (core/interruption.hpp).
// The memory one trial of `scenario` holds at its peak (bytes, an upper
// estimate: the world's arrays, both robot indexes, the resource field and the
// pheromone board), known before anything is allocated.
std::int64_t trial_memory_bytes(const Scenario& scenario);

RunResult run_trial(const Scenario& scenario, const Strategy& strategy, Distribution distribution,
                    std::uint64_t seed);

class World;
// Runs a world not yet stepped to its end exactly as run_trial does (the same
// result, deliveries by minute included), calling `after_each_tick` after
// every tick when given: a replay recorder reads the world there, and only reads.
RunResult finish_trial(World& world, const std::function<void()>& after_each_tick);

// Runs `world` to `tick` (or its end), checking for SIGINT/SIGTERM every 4
// simulated seconds of its own clock: throws forage::Interrupted, leaving the
// world between two ticks.
void run_interruptibly(World& world, std::int64_t tick);
// The result of a world run to its end (by run_trial or step by step, as the
// Python module's trace does): the same numbers either way.
RunResult final_result(const World& world);

}  // namespace forage::sim
