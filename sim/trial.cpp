#include "sim/trial.hpp"

#include "sim/world.hpp"

namespace forage::sim {

RunResult run_trial(const Scenario& scenario, const Strategy& strategy, Distribution distribution,
                    std::uint64_t seed) {
  World world(scenario, strategy, distribution, seed);
  world.run_to_end();
  return final_result(world);
}

RunResult final_result(const World& world) {
  RunResult result = world.result();
  // Deliveries per minute over the whole scenario, even when the swarm finished early.
  const double duration = world.scenario().duration;
  result.deliveries_per_minute = duration > 0 ? result.resources_delivered / (duration / 60.0) : 0;
  return result;
}

}  // namespace forage::sim
