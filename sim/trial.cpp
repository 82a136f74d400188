#include "sim/trial.hpp"

#include <algorithm>
#include <cmath>

#include "core/interruption.hpp"
#include "sim/resource_field.hpp"
#include "sim/world.hpp"

namespace forage::sim {

std::int64_t trial_memory_bytes(const Scenario& scenario) {
  const auto robots = static_cast<std::int64_t>(scenario.robots);
  const auto resources = static_cast<std::int64_t>(scenario.resources);
  // Per robot: state arrays, motion, the last look's 16 neighbours, the
  // contacts reserved (8 a robot, with the solver's slots for them and its
  // waves), random stream and controller state, with room to spare (about
  // 1,690 bytes a robot with the hashes' buckets and the pair search, counted
  // by tests/sim_allocation_test.cpp on 240 robots); two robot hashes of >= 16 buckets a
  // robot, rounded up to a power of two (so up to 32), 4 bytes each, and
  // the fine one's cell list: 8 bytes a bucket, 28 a robot, and its pair
  // search: 80 a robot (its order, keys and positions, 4 pairs, a cache).
  constexpr std::int64_t kPerRobot = 1536;
  constexpr std::int64_t kBase = 1 << 20;
  const std::int64_t robot_index = (2 * 32 * 4 + 32 * 8 + 28 + 80) * std::max<std::int64_t>(robots, 16);
  const std::int64_t pheromones = (resources + robots) * static_cast<std::int64_t>(sizeof(Pheromone));
  // The resource field's cell size, as World sizes it: the largest query radius.
  const double query = std::max({scenario.survey_radius, scenario.pickup_range, scenario.pile_grid,
                                 scenario.resource_spacing});
  return kBase + kPerRobot * robots + robot_index +
         ResourceField::bytes_for(scenario.half_size(), query, scenario.resources) + pheromones;
}

void run_interruptibly(World& world, std::int64_t tick) {
  // Slices of 4 simulated seconds on the world's own clock: a fraction of a
  // second of wall time even for large swarms, and slicing does not change
  // the run (run_until only stops between ticks).
  const auto slice = std::max<std::int64_t>(1, 4 * static_cast<std::int64_t>(world.scenario().ticks_per_second));
  while (world.tick() < tick && !world.finished()) {
    throw_if_interrupted();
    world.run_until(std::min(tick, world.tick() + slice));
  }
}

RunResult run_trial(const Scenario& scenario, const Strategy& strategy, Distribution distribution,
                    std::uint64_t seed, Engine engine) {
  throw_if_interrupted();
  World world(scenario, strategy, distribution, seed);
  world.set_engine(engine);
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
      throw_if_interrupted();
      while (world.tick() < until && !world.finished()) {
        world.step();
        after_each_tick();
      }
    } else {
      run_interruptibly(world, until);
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
