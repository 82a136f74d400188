// The fast engine against the reference engine (sim/trial.hpp, Engine): the
// same run bit for bit, checked tick by tick (every robot's position, heading,
// load and activity) and at the end (every counter, the delivery hash, the
// deliveries by minute, every ADMA decision), for every shipped strategy, every
// distribution, a cramped arena and a large swarm.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>

#include "benchmarks/simulation_benchmark.hpp"
#include "sim/world.hpp"
#include "tests/support/run_result_equality.hpp"

namespace forage::sim {
namespace {

Strategy shipped(const std::string& name) {
  return load_strategy(FORAGE_SOURCE_DIR "/params/" + name + ".yaml").strategy;
}

using test_support::bits;

// The first robot whose state differs between the worlds, or -1.
int first_difference(const World& fast, const World& reference) {
  for (int i = 0; i < fast.robot_count(); ++i) {
    if (bits(fast.robot_x(i)) != bits(reference.robot_x(i)) || bits(fast.robot_y(i)) != bits(reference.robot_y(i)) ||
        bits(fast.robot_heading(i)) != bits(reference.robot_heading(i)) ||
        fast.robot_carrying(i) != reference.robot_carrying(i) ||
        fast.robot_activity(i) != reference.robot_activity(i) ||
        fast.robot_strategy(i) != reference.robot_strategy(i))
      return i;
  }
  return -1;
}

// Runs both engines in lockstep; a failure names the first tick and robot
// that differ. Returns the reference's result.
RunResult expect_same_run(const Scenario& scenario, const std::string& strategy_name, Distribution distribution,
                     std::uint64_t seed) {
  SCOPED_TRACE(strategy_name + " on " + distribution_name(distribution) + ", " + std::to_string(scenario.robots) +
               " robots, seed " + std::to_string(seed));
  const Strategy strategy = shipped(strategy_name);
  World fast(scenario, strategy, distribution, seed);
  World reference(scenario, strategy, distribution, seed);
  EXPECT_EQ(fast.engine(), Engine::fast) << "the fast engine is the default";
  reference.set_engine(Engine::reference);
  fast.record_decisions(true);
  reference.record_decisions(true);
  while (!reference.finished()) {
    reference.step();
    fast.step();
    const int robot = first_difference(fast, reference);
    const bool same = robot == -1 && fast.resources_delivered() == reference.resources_delivered() &&
                      fast.pheromones().active() == reference.pheromones().active() &&
                      fast.resources().remaining() == reference.resources().remaining();
    if (!same) {
      ADD_FAILURE() << "the engines differ at tick " << reference.tick() << " (robot " << robot << ")";
      return final_result(reference);
    }
  }
  EXPECT_TRUE(fast.finished());
  const RunResult b = final_result(reference);
  test_support::expect_same_result(final_result(fast), b);
  EXPECT_EQ(fast.redistributions(), reference.redistributions());
  EXPECT_EQ(fast.decisions().size(), reference.decisions().size());
  for (std::size_t n = 0; n < std::min(fast.decisions().size(), reference.decisions().size()); ++n) {
    const Decision &x = fast.decisions()[n], &y = reference.decisions()[n];
    EXPECT_TRUE(x.tick == y.tick && x.robot == y.robot && x.point == y.point && bits(x.stimulus) == bits(y.stimulus) &&
                x.choice == y.choice)
        << "decision " << n;
  }
  // Not a vacuous comparison: the robots met each other.
  EXPECT_GT(b.collisions, 0);
  return b;
}

const Distribution kDistributions[] = {Distribution::uniform, Distribution::clustered, Distribution::powerlaw,
                                       Distribution::jumble, Distribution::mystery};

class EveryStrategy : public ::testing::TestWithParam<const char*> {};

TEST_P(EveryStrategy, FastEngineEqualsReferenceOnEveryDistribution) {
  Scenario scenario = default_scenario();
  scenario.duration = 480;
  scenario.jumble_period = 200;  // two re-placements in the run
  int delivered = 0;
  for (const Distribution distribution : kDistributions)
    delivered += expect_same_run(scenario, GetParam(), distribution, 5).resources_delivered;
  EXPECT_GT(delivered, 0) << "the runs compared deliveries too";
}

INSTANTIATE_TEST_SUITE_P(Shipped, EveryStrategy,
                         ::testing::Values("CPFA_u", "CPFA_c", "CPFA_p", "CPFA_j", "CPFA_m", "adma", "ddsa"));

// A crowd that never thins: 48 robots started nearly touching in a 3 m arena
// (a symmetric grid, where exactly equal distances can occur), so slides,
// blocked drives and walls happen all the time.
Scenario cramped_scenario() {
  Scenario scenario = default_scenario();
  scenario.arena_size = 3.0;
  scenario.resources = 60;
  scenario.robots = 48;
  scenario.start_columns = 8;
  scenario.start_rows = 6;
  scenario.start_spacing = 2 * scenario.robot_radius + 0.005;
  scenario.duration = 240;
  return scenario;
}

TEST(FastEngine, EqualsReferenceInACrampedArena) {
  const Scenario scenario = cramped_scenario();
  for (const char* name : {"CPFA_c", "adma", "ddsa"}) expect_same_run(scenario, name, Distribution::clustered, 9);
}

// ARGoS's gripper (a disc on the front rim that the rays see) and drive ramp, off by default: the fast
// engine casts the rays at the grippers too, from the look's neighbours, a small swarm's all-pairs scan
// and the cell list alike.
TEST(FastEngine, EqualsReferenceWithTheGripperAndTheDriveRamp) {
  Scenario cramped = cramped_scenario();
  Scenario large = evaluators::scaled_scenario(default_scenario(), 240, 40);
  for (Scenario* scenario : {&cramped, &large}) scenario->gripper_radius = 0.01, scenario->drive_ramp = 1;
  for (const char* name : {"CPFA_c", "ddsa"}) expect_same_run(cramped, name, Distribution::clustered, 9);
  expect_same_run(large, "CPFA_u", Distribution::uniform, 3);
}

// dynamics2d's sub-steps (contact_sub_steps, 1 by default): both engines solve the crowd the same way,
// in the cramped arena and at the 240-robot start.
TEST(FastEngine, EqualsReferenceWithContactSubSteps) {
  Scenario cramped = cramped_scenario();
  Scenario large = evaluators::scaled_scenario(default_scenario(), 240, 40);
  for (Scenario* scenario : {&cramped, &large}) scenario->contact_sub_steps = 10;
  for (const char* name : {"CPFA_c", "ddsa"}) expect_same_run(cramped, name, Distribution::clustered, 9);
  expect_same_run(large, "CPFA_u", Distribution::uniform, 3);
}

// chipmunk's contacts (chipmunk_contacts, off by default), with its sub-steps and friction: both engines
// carry the same impulses from step to step, in the cramped arena and at the 240-robot start.
TEST(FastEngine, EqualsReferenceWithChipmunkContacts) {
  Scenario cramped = cramped_scenario();
  Scenario large = evaluators::scaled_scenario(default_scenario(), 240, 40);
  for (Scenario* scenario : {&cramped, &large})
    scenario->contact_sub_steps = 10, scenario->chipmunk_contacts = 1, scenario->contact_friction = 0.49;
  for (const char* name : {"CPFA_c", "ddsa"}) expect_same_run(cramped, name, Distribution::clustered, 9);
  expect_same_run(large, "CPFA_u", Distribution::uniform, 3);
}

// The start crowd of 240 robots (40 s: the costly part of a large run).
TEST(FastEngine, EqualsReferenceInALargeSwarm) {
  const Scenario scenario = evaluators::scaled_scenario(default_scenario(), 240, 40);
  expect_same_run(scenario, "CPFA_u", Distribution::uniform, 3);
  expect_same_run(scenario, "adma", Distribution::powerlaw, 4);
  expect_same_run(scenario, "ddsa", Distribution::jumble, 6);
}

// The engine may be switched between any two steps, and the proximity shortcuts turned off and on: a
// small swarm's fast engine keeps no robot index, so the reference engine must find it brought up to
// date. Checked tick by tick against a world on the reference engine all along, for a small swarm and
// one that keeps its indexes.
TEST(FastEngine, SwitchingEnginesMidRunChangesNothing) {
  for (const int robots : {24, 60}) {  // the fast engine of 48 robots or fewer keeps no index
    Scenario scenario = default_scenario();
    scenario.robots = robots;
    scenario.start_columns = robots / 4;
    scenario.duration = 600;
    SCOPED_TRACE(std::to_string(robots) + " robots");
    const Strategy strategy = shipped("CPFA_c");
    World switching(scenario, strategy, Distribution::clustered, 12);
    World reference(scenario, strategy, Distribution::clustered, 12);
    reference.set_engine(Engine::reference);
    while (!reference.finished()) {
      // 40 ticks on each engine in turn, and every fifth turn of the reference without its shortcuts.
      const std::int64_t turn = reference.tick() / 40;
      switching.set_engine(turn % 2 == 0 ? Engine::fast : Engine::reference);
      switching.set_proximity_shortcuts(turn % 10 != 9);
      reference.step();
      switching.step();
      const int robot = first_difference(switching, reference);
      ASSERT_EQ(robot, -1) << "the worlds differ at tick " << reference.tick();
    }
    test_support::expect_same_result(final_result(switching), final_result(reference));
    EXPECT_GT(reference.result().collisions, 0) << "the robots met each other";
  }
}

// run_trial runs either engine; both equal the reference without its
// proximity shortcuts (the plain full ring on every robot every tick).
TEST(FastEngine, RunTrialRunsEitherEngineAndBothEqualTheUnprunedRing) {
  Scenario scenario = default_scenario();
  scenario.duration = 300;
  const Strategy strategy = shipped("adma");
  const RunResult fast = run_trial(scenario, strategy, Distribution::clustered, 8);
  const RunResult reference = run_trial(scenario, strategy, Distribution::clustered, 8, Engine::reference);
  EXPECT_EQ(fast.delivery_hash, reference.delivery_hash);
  EXPECT_EQ(fast.delivered_by_minute, reference.delivered_by_minute);
  EXPECT_EQ(bits(fast.distance_driven), bits(reference.distance_driven));
  World exact(scenario, strategy, Distribution::clustered, 8);
  exact.set_proximity_shortcuts(false);
  exact.run_to_end();
  EXPECT_EQ(exact.result().delivery_hash, fast.delivery_hash);
  EXPECT_EQ(exact.result().collisions, fast.collisions);
}

// Timing robot by robot (forage bench's split) changes no result, and the
// split tells a crowd from open ground.
TEST(FastEngine, ProfilingChangesNoResultAndSplitsAloneRobotsFromTheCrowd) {
  Scenario scenario = default_scenario();
  scenario.duration = 300;
  const Strategy strategy = shipped("CPFA_u");
  World profiled(scenario, strategy, Distribution::uniform, derive_seed(2024, 0));
  profiled.enable_profiling(true);
  profiled.run_to_end();
  const RunResult plain = run_trial(scenario, strategy, Distribution::uniform, derive_seed(2024, 0));
  EXPECT_EQ(final_result(profiled).delivery_hash, plain.delivery_hash);
  EXPECT_EQ(bits(final_result(profiled).distance_driven), bits(plain.distance_driven));
  const StepProfile& profile = profiled.profile();
  EXPECT_EQ(profile.robot_ticks, scenario.total_ticks() * scenario.robots);
  EXPECT_GT(profile.lone_seconds, 0);
  EXPECT_GT(profile.crowd_seconds, 0);

  Scenario hour = default_scenario();  // past the start crowd
  const auto open = evaluators::profile_robot_time(hour, strategy, Distribution::uniform);
  Scenario cramped = hour;
  cramped.arena_size = 3.0;
  cramped.resources = 60;
  const auto crowd = evaluators::profile_robot_time(cramped, strategy, Distribution::uniform);
  EXPECT_GT(open.lone_share_of_robot_ticks, 0.5) << "most of a default hour is robots on their own";
  EXPECT_LT(crowd.lone_share_of_robot_ticks, open.lone_share_of_robot_ticks / 2) << "24 robots on 3 m are a crowd";
  for (const auto& split : {open, crowd}) {
    EXPECT_GE(split.lone_share_of_time, 0);
    EXPECT_LE(split.lone_share_of_time, 1);
    EXPECT_GE(split.bound_if_alone_robots_were_free, 1);
  }
}

}  // namespace
}  // namespace forage::sim
