// World and robot model (docs/model.md section 2) and the CPFA formulas (section 4).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "core/yaml_reader.hpp"
#include "sim/cpfa_controller.hpp"
#include "sim/world.hpp"

namespace forage::sim {
namespace {

Strategy shipped(const std::string& name) {
  return load_strategy(FORAGE_SOURCE_DIR "/params/" + name + ".yaml").strategy;
}

struct ModelCase {
  const char* strategy;
  Distribution distribution;
  double departure_distance;  // every robot gets this far from the nest centre in the first 15 minutes
};

class WholeDefaultRun : public ::testing::TestWithParam<ModelCase> {};

// Every CPFA robot first drives to the nest centre (as in CPFA-ARGoS), so the
// swarm takes minutes to get out of its own crowd; it must get out.
TEST_P(WholeDefaultRun, RobotsNeverSinkIntoEachOtherNeverLeaveTheArenaAndAllLeaveTheNestCrowd) {
  const Scenario scenario = default_scenario();
  World world(scenario, shipped(GetParam().strategy), GetParam().distribution, 21);
  const double wall = scenario.half_size() - scenario.robot_radius;
  const double minimum = 2 * scenario.robot_radius;
  std::vector<bool> left_nest(static_cast<std::size_t>(scenario.robots), false);
  int outside = 0;
  double deepest = 0.0;  // m, the most two bodies overlap
  while (!world.finished()) {
    world.step();
    for (int i = 0; i < world.robot_count(); ++i) {
      const double x = world.robot_x(i), y = world.robot_y(i);
      if (std::abs(x) > wall + 1e-12 || std::abs(y) > wall + 1e-12) ++outside;
      if (world.time() <= 900.0 && std::hypot(x, y) > GetParam().departure_distance)
        left_nest[static_cast<std::size_t>(i)] = true;
      for (int j = i + 1; j < world.robot_count(); ++j)
        deepest = std::max(deepest, minimum - std::hypot(x - world.robot_x(j), y - world.robot_y(j)));
    }
  }
  // Bodies in a crowd may press into each other by a little, as in ARGoS
  // (1.8 mm at most in its 48-robot trace, docs/fidelity.md), never sink in
  // (before bodies were moved apart after the solve: 37 mm).
  EXPECT_LT(deepest, 0.003);
  EXPECT_EQ(outside, 0);
  for (std::size_t i = 0; i < left_nest.size(); ++i)
    EXPECT_TRUE(left_nest[i]) << "robot " << i << " was never more than " << GetParam().departure_distance
                              << " m from the nest in the first 15 minutes";
  // A crowded nest must not gridlock: the swarm keeps delivering all hour.
  EXPECT_GT(world.resources_delivered(), 100);
}

INSTANTIATE_TEST_SUITE_P(Strategies, WholeDefaultRun,
                         // DDSA's first circuits are small squares round the nest by design
                         // (robot 1's is 0.36 m across): there, leaving means leaving the nest disc.
                         ::testing::Values(ModelCase{"CPFA_u", Distribution::uniform, 1.0},
                                           ModelCase{"CPFA_c", Distribution::clustered, 1.0},
                                           ModelCase{"adma", Distribution::powerlaw, 1.0},
                                           ModelCase{"ddsa", Distribution::uniform, 0.25}),
                         [](const auto& info) { return std::string(info.param.strategy); });

// The distances one robot drives in its ticks, rounded to the micrometre, over its first `seconds`.
std::set<long> lone_drive_steps(const Strategy& strategy, int seconds, int drive_ramp) {
  Scenario scenario = default_scenario();
  scenario.drive_ramp = drive_ramp;
  scenario.robots = 1;
  scenario.start_columns = scenario.start_rows = 1;
  World world(scenario, strategy, Distribution::uniform, 3);
  std::set<long> steps;
  double x = world.robot_x(0), y = world.robot_y(0);
  while (world.time() < seconds) {
    world.step();
    const double step = std::hypot(world.robot_x(0) - x, world.robot_y(0) - y);
    x = world.robot_x(0), y = world.robot_y(0);
    if (step > 0) steps.insert(std::lround(step * 1e6));
  }
  return steps;
}

// ARGoS's lone foot-bot, traced: a drive from rest covers 8.046 mm of a full
// tick's 10 at 16 ticks a second and a stop 1.954 mm more (3.308 and 1.692 of
// 5 at DDSA's 32); the wheels' 15 N on body and gripper allow no more. A drive
// taken up a tenth of a tick late, as a turn is, would be 9 and 1 mm.
TEST(Motion, ADriveRampsUpAndDownAsTheWheelsForceLimitAllows) {
  EXPECT_EQ(lone_drive_steps(shipped("CPFA_u"), 600, 1), (std::set<long>{1954, 8046, 10000}));
  EXPECT_EQ(lone_drive_steps(Strategy{DdsaSettings{}}, 600, 1), (std::set<long>{1692, 3308, 5000}));
  // Off (the default until the crowd holds with it), a drive is a tenth of a tick late.
  EXPECT_EQ(lone_drive_steps(shipped("CPFA_u"), 600, 0), (std::set<long>{1000, 9000, 10000}));
}

// The rays see another robot's gripper, a 1 cm disc on the front of its rim
// (dynamics2d's foot-bot): in the crowd at the nest a ray that passes in front
// of a body hits it, and the robots turn away where they would have driven on.
TEST(Sensing, TheRingSeesTheOtherRobotsGrippers) {
  const auto positions_after = [](double gripper_radius) {
    Scenario scenario = default_scenario();
    scenario.robots = 48;
    scenario.start_columns = 9, scenario.start_rows = 6;  // the grid forage grows for 48 robots
    scenario.gripper_radius = gripper_radius;
    World world(scenario, shipped("CPFA_u"), Distribution::uniform, 5);
    world.run_until(60 * scenario.ticks_per_second);
    std::vector<double> positions;
    for (int robot = 0; robot < world.robot_count(); ++robot) positions.push_back(world.robot_x(robot));
    return std::pair{positions, world.result().collisions};
  };
  const auto [with_grippers, collisions_with] = positions_after(0.01);
  const auto [without, collisions_without] = positions_after(0.0);
  EXPECT_NE(with_grippers, without);
  EXPECT_NE(collisions_with, collisions_without);
}

// dynamics2d steps its bodies ten times a tick (contact_sub_steps 10): a crowd pressed together in a
// 3 m arena keeps within the 3 mm of the whole default run and inside the arena, and it moves otherwise
// than with one solve a tick.
TEST(Bodies, ContactSubStepsKeepACrampedCrowdApartAndChangeHowItMoves) {
  const auto run = [](int sub_steps, double& deepest) {
    Scenario scenario = default_scenario();
    scenario.arena_size = 3.0, scenario.resources = 60, scenario.duration = 240;
    scenario.robots = 48, scenario.start_columns = 8, scenario.start_rows = 6;
    scenario.start_spacing = 2 * scenario.robot_radius + 0.005;
    scenario.contact_sub_steps = sub_steps;
    World world(scenario, Strategy{DdsaSettings{}}, Distribution::clustered, 9);
    const double wall = scenario.half_size() - scenario.robot_radius;
    deepest = 0.0;
    while (!world.finished()) {
      world.step();
      for (int i = 0; i < world.robot_count(); ++i) {
        EXPECT_LE(std::max(std::abs(world.robot_x(i)), std::abs(world.robot_y(i))), wall + 1e-12);
        for (int j = i + 1; j < world.robot_count(); ++j)
          deepest = std::max(deepest, 2 * scenario.robot_radius - std::hypot(world.robot_x(i) - world.robot_x(j),
                                                                              world.robot_y(i) - world.robot_y(j)));
      }
    }
    std::vector<double> positions;
    for (int i = 0; i < world.robot_count(); ++i) positions.push_back(world.robot_x(i));
    return positions;
  };
  double deepest_sub_stepped = 0.0, deepest_once = 0.0;
  const std::vector<double> sub_stepped = run(10, deepest_sub_stepped);
  const std::vector<double> once = run(1, deepest_once);
  EXPECT_LT(deepest_sub_stepped, 0.003);
  EXPECT_GT(deepest_sub_stepped, 0.0) << "the bodies pressed together";
  EXPECT_NE(sub_stepped, once);
}

// With chipmunk's contacts the bodies of DDSA's 48-robot start jam stay a fraction of a millimetre into
// each other, as ARGoS's do (in its trace of this start, 0.13-0.15 mm on average a minute), where forage's
// own contacts move them apart to touching.
TEST(Bodies, ChipmunkContactsLeaveAJamOverlappingByAFractionOfAMillimetre) {
  const auto mean_overlap = [](int chipmunk) {
    Scenario scenario = default_scenario();
    scenario.robots = 48, scenario.duration = 120;
    scenario.contact_sub_steps = 10, scenario.chipmunk_contacts = chipmunk;
    World world(scenario, Strategy{DdsaSettings{}}, Distribution::uniform, 1);
    double overlap = 0.0, deepest = 0.0;
    int overlapping = 0;
    while (!world.finished()) {
      world.step();
      for (int i = 0; i < world.robot_count(); ++i)
        for (int j = i + 1; j < world.robot_count(); ++j) {
          const double depth = 2 * scenario.robot_radius - std::hypot(world.robot_x(i) - world.robot_x(j),
                                                                      world.robot_y(i) - world.robot_y(j));
          if (depth <= 1e-9) continue;
          overlap += depth, deepest = std::max(deepest, depth), ++overlapping;
        }
    }
    EXPECT_LT(deepest, 0.01);
    return overlapping == 0 ? 0.0 : overlap / overlapping;
  };
  const double chipmunk = mean_overlap(1), own = mean_overlap(0);
  EXPECT_GT(chipmunk, 0.00005);
  EXPECT_LT(chipmunk, 0.0005);
  EXPECT_LT(own, chipmunk / 10);
}

TEST(Formulas, PoissonCdfAgainstHandComputedValues) {
  // e^-1; e^-1.5 (1 + 1.5 + 1.5^2/2); e^-l (1 + l + l^2/2 + l^3/6) with l = 12.6571.
  EXPECT_NEAR(poisson_cdf(0, 1.0), 0.36787944117144233, 1e-15);
  EXPECT_NEAR(poisson_cdf(2, 1.5), 0.8088468305380581, 1e-15);
  EXPECT_NEAR(poisson_cdf(3, 12.6571), 0.0013749305625078876, 1e-15);
  EXPECT_DOUBLE_EQ(poisson_cdf(5, 0.0), 1.0);
}

TEST(Formulas, InformedSearchSigmaStartsAt4PiAndDecaysToOmega) {
  constexpr double four_pi = 4 * std::numbers::pi;
  EXPECT_DOUBLE_EQ(informed_search_sigma(0.5, 0.2, 0), four_pi);
  // 0.5 + (4 pi - 0.5) e^-0.6
  EXPECT_NEAR(informed_search_sigma(0.5, 0.2, 3), 7.12216459858334, 1e-12);
  EXPECT_NEAR(informed_search_sigma(0.5, 0.2, 1000), 0.5, 1e-12);
}

TEST(Formulas, PheromoneDecaysExponentiallyAndIsRemovedBelowOneThousandth) {
  PheromoneBoard board;
  board.clear();
  board.lay(1.0, 2.0, 0.0, 0.5);
  EXPECT_NEAR(PheromoneBoard::weight(board.pheromones()[0], 2.0), std::exp(-1.0), 1e-15);
  // exp(-0.5 t) = 0.001 at t = ln(1000) / 0.5 = 13.815510557964274 s.
  board.remove_expired(13.81);
  EXPECT_EQ(board.active(), 1);
  board.remove_expired(13.82);
  EXPECT_EQ(board.active(), 0);
}

TEST(Formulas, PheromonesKeepTheirOwnDecayRate) {
  PheromoneBoard board;
  board.clear();
  board.lay(0, 0, 0.0, 2.0);   // gone after ln(1000) / 2 = 3.45 s
  board.lay(1, 1, 0.0, 0.1);   // gone after 69.1 s
  board.remove_expired(10.0);
  ASSERT_EQ(board.active(), 1);
  EXPECT_EQ(board.pheromones()[0].decay_rate, 0.1);
}

TEST(Formulas, PheromoneChosenInProportionToWeight) {
  PheromoneBoard board;
  board.clear();
  board.lay(0, 0, 0.0, 0.0);                 // weight 1
  board.lay(1, 1, 0.0, std::log(3.0));       // weight 1/3 at t = 1
  Random random(9);
  int first = 0;
  constexpr int draws = 40000;
  for (int i = 0; i < draws; ++i) first += board.pick(1.0, random) == 0;
  EXPECT_NEAR(first / double(draws), 0.75, 0.01);  // 1 / (1 + 1/3)
}

TEST(Determinism, SameSeedSameRunAndShortcutsChangeNothing) {
  Scenario scenario = default_scenario();
  scenario.duration = 1200;
  for (const char* name : {"CPFA_c", "adma", "ddsa"}) {
    const Strategy strategy = shipped(name);
    const RunResult first = run_trial(scenario, strategy, Distribution::powerlaw, 77);
    const RunResult second = run_trial(scenario, strategy, Distribution::powerlaw, 77);
    EXPECT_EQ(first.delivery_hash, second.delivery_hash) << name;
    EXPECT_EQ(first.collisions, second.collisions) << name;
    World exact(scenario, strategy, Distribution::powerlaw, 77);
    exact.set_proximity_shortcuts(false);
    exact.run_to_end();
    const RunResult reference = exact.result();
    EXPECT_EQ(reference.delivery_hash, first.delivery_hash) << name << ": the proximity shortcuts are not exact";
    EXPECT_EQ(reference.collisions, first.collisions) << name << ": the proximity shortcuts changed a reading";
    EXPECT_EQ(reference.distance_driven, first.distance_driven) << name;
    EXPECT_GT(first.resources_delivered, 0) << name;
  }
  EXPECT_NE(run_trial(scenario, shipped("CPFA_u"), Distribution::uniform, 1).delivery_hash,
            run_trial(scenario, shipped("CPFA_u"), Distribution::uniform, 2).delivery_hash);
}

TEST(Pickup, OnlyWhileSearchingAndTheSurveyCountsTheOthersNearby) {
  // DDSA robots never survey; CPFA robots do: ADMA's pickup decisions see n.
  Scenario scenario = default_scenario();
  scenario.duration = 900;
  World world(scenario, shipped("adma"), Distribution::clustered, 4);
  world.record_decisions(true);
  world.run_to_end();
  // The survey is centred on the robot, which is within pickup_range of the resource it picked: the
  // others it can count are the grid's points within survey_radius + pickup_range of that one.
  int countable = 0;
  const double reach = scenario.survey_radius + scenario.pickup_range;
  for (int column = -4; column <= 4; ++column)
    for (int row = -4; row <= 4; ++row)
      countable += (column != 0 || row != 0) && std::hypot(column * scenario.pile_grid, row * scenario.pile_grid) <= reach;
  int pickups = 0, dense = 0;
  for (const Decision& decision : world.decisions()) {
    if (decision.point != DecisionPoint::pickup) continue;
    ++pickups;
    EXPECT_LE(decision.stimulus, countable) << "on a " << scenario.pile_grid << " m grid";
    dense += decision.stimulus >= 3;
  }
  int carrying = 0;
  for (int i = 0; i < world.robot_count(); ++i) carrying += world.robot_carrying(i);
  EXPECT_EQ(pickups, world.resources_delivered() + carrying) << "one decision per pickup";
  EXPECT_GT(dense, pickups / 2) << "in clusters most pickups see 3 or more neighbours";
}

}  // namespace
}  // namespace forage::sim
