#include "sim/trial.hpp"

#include "sim/world.hpp"

#include <algorithm>
#include <cmath>

namespace forage::sim {

RunResult run_trial(const Scenario& scenario, const Strategy& strategy, Distribution distribution,
                    std::uint64_t seed) {
  World world(scenario, strategy, distribution, seed);
  return finish_trial(world, {});
}

RunResult finish_trial(World& world, const std::function<void()>& after_each_tick) {
  // Minute by minute (the same run as one run_to_end: run_until only stops
  // between ticks), recording the cumulative deliveries. The world's clock,
  // not the given scenario's: DDSA brings its own.
  const Scenario& run = world.scenario();
  const std::int64_t total = run.total_ticks();
  const auto minute = std::max<std::int64_t>(1, std::llround(60.0 * run.ticks_per_second));
  std::vector<int> by_minute;
  by_minute.reserve(static_cast<std::size_t>((total + minute - 1) / minute));
  for (std::int64_t tick = minute;; tick += minute) {
    const std::int64_t until = std::min(tick, total);
    if (after_each_tick) {
      while (world.tick() < until && !world.finished()) {
        world.step();
        after_each_tick();
      }
    } else {
      world.run_until(until);
    }
    by_minute.push_back(world.resources_delivered());
    if (tick >= total) break;
  }
  RunResult result = final_result(world);
  result.delivered_by_minute = std::move(by_minute);
  return result;
}

RunResult final_result(const World& world) {
  RunResult result = world.result();
  // Deliveries per minute over the whole scenario, even when the swarm finished early.
  const double duration = world.scenario().duration;
  result.deliveries_per_minute = duration > 0 ? result.resources_delivered / (duration / 60.0) : 0;
  return result;
}

}  // namespace forage::sim
