// Resource distributions (docs/model.md section 3): totals, spacing, power-law tiers,
// jumble re-placement and mystery's single draw.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <vector>

#include "sim/placement.hpp"
#include "sim/world.hpp"

namespace forage::sim {
namespace {

std::vector<std::array<double, 2>> present_resources(const ResourceField& field) {
  std::vector<std::array<double, 2>> points;
  for (int i = 0; i < field.placed(); ++i)
    if (field.present(i)) points.push_back({field.x(i), field.y(i)});
  return points;
}

ResourceField place(BasicDistribution distribution, const Scenario& scenario, std::uint64_t seed) {
  ResourceField field;
  field.configure(scenario.half_size(), 0.3, scenario.resources);
  Random random(seed);
  place_resources(field, scenario.resources, distribution, scenario, random);
  return field;
}

// Piles are the connected groups of resources one grid step apart.
std::vector<int> pile_sizes(const std::vector<std::array<double, 2>>& points, double grid) {
  std::vector<int> parent(points.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = i + 1; j < points.size(); ++j)
      if (std::hypot(points[i][0] - points[j][0], points[i][1] - points[j][1]) < grid * 1.01)
        parent[root(static_cast<int>(i))] = root(static_cast<int>(j));
  std::map<int, int> sizes;
  for (std::size_t i = 0; i < points.size(); ++i) ++sizes[root(static_cast<int>(i))];
  std::vector<int> result;
  for (const auto& [unused, size] : sizes) result.push_back(size);
  std::sort(result.begin(), result.end(), std::greater<>());
  return result;
}

class EveryBasicDistribution : public ::testing::TestWithParam<BasicDistribution> {};

TEST_P(EveryBasicDistribution, PlacesExactlyTheTotalAndKeepsTheSpacingRules) {
  const Scenario scenario = default_scenario();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const ResourceField field = place(GetParam(), scenario, seed);
    const auto points = present_resources(field);
    ASSERT_EQ(static_cast<int>(points.size()), scenario.resources);
    double closest = 1e9;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double x = points[i][0], y = points[i][1];
      EXPECT_GE(std::hypot(x, y), scenario.nest_clearance);
      EXPECT_LE(std::abs(x), scenario.half_size());
      EXPECT_LE(std::abs(y), scenario.half_size());
      for (std::size_t j = i + 1; j < points.size(); ++j)
        closest = std::min(closest, std::hypot(x - points[j][0], y - points[j][1]));
    }
    EXPECT_GE(closest, scenario.resource_spacing - 1e-9) << basic_distribution_name(GetParam());
  }
}

INSTANTIATE_TEST_SUITE_P(Distributions, EveryBasicDistribution,
                         ::testing::Values(BasicDistribution::uniform, BasicDistribution::clustered,
                                           BasicDistribution::powerlaw));

TEST(PowerLaw, TiersFor1280AreOne256FourOf64SixteenOf16SixtyFourOf4And256Singles) {
  const auto sizes = powerlaw_pile_sizes(1280);
  std::map<int, int> count;
  for (const int size : sizes) ++count[size];
  EXPECT_EQ(count, (std::map<int, int>{{256, 1}, {64, 4}, {16, 16}, {4, 64}, {1, 256}}));
}

TEST(PowerLaw, OtherTotalsStayExactByShrinkingTheLargestPile) {
  for (const int total : {100, 999, 1281, 5000}) {
    const auto sizes = powerlaw_pile_sizes(total);
    EXPECT_EQ(std::accumulate(sizes.begin(), sizes.end(), 0), total) << total;
    EXPECT_LE(sizes.front(), 256);
  }
}

TEST(PowerLaw, PlacedPilesAreTheTiers) {
  // Piles may touch (as in CPFA-ARGoS); in a sparse arena they do not, so
  // each one can be told apart.
  Scenario scenario = default_scenario();
  scenario.arena_size = 200;
  const auto piles = pile_sizes(present_resources(place(BasicDistribution::powerlaw, scenario, 7)), scenario.pile_grid);
  std::map<int, int> count;
  for (const int size : piles) ++count[size];
  EXPECT_EQ(count, (std::map<int, int>{{256, 1}, {64, 4}, {16, 16}, {4, 64}, {1, 256}}));
}

TEST(Clustered, FourEqualSquareClusters) {
  const Scenario scenario = default_scenario();
  const auto piles = pile_sizes(present_resources(place(BasicDistribution::clustered, scenario, 3)), scenario.pile_grid);
  EXPECT_EQ(piles, (std::vector<int>{320, 320, 320, 320}));
  EXPECT_EQ(cluster_sizes(1281, 4), (std::vector<int>{321, 320, 320, 320}));
}

TEST(Placement, ImpossibleSpacingIsAClearError) {
  Scenario scenario = default_scenario();
  scenario.arena_size = 2.0;
  scenario.resources = 5000;
  EXPECT_THROW(place(BasicDistribution::uniform, scenario, 1), std::runtime_error);
}

TEST(Jumble, RePlacesAt20And40MinutesAndConservesTheUncollectedCount) {
  Scenario scenario = default_scenario();
  scenario.duration = 2700;
  const auto strategy = load_strategy(FORAGE_SOURCE_DIR "/params/CPFA_u.yaml").strategy;
  World world(scenario, strategy, Distribution::jumble, 11);
  const std::int64_t period = 1200 * scenario.ticks_per_second;
  for (const int expected : {1, 2}) {
    world.run_until(expected * period - 1);
    EXPECT_EQ(world.redistributions(), expected - 1);
    const int before = world.resources().remaining();
    const auto placed_before = present_resources(world.resources());
    world.step();
    EXPECT_EQ(world.redistributions(), expected) << "at " << expected * 20 << " minutes";
    // The re-placement comes before the robots' step (ARGoS's order), which
    // may already pick some of the new ones up.
    EXPECT_EQ(world.resources().placed(), before) << "re-placement must conserve the uncollected count";
    EXPECT_NE(present_resources(world.resources()), placed_before) << "resources were not moved";
  }
  world.run_to_end();
  EXPECT_EQ(world.redistributions(), 2);
}

TEST(Jumble, DrawsEachBasicDistributionOverManySeeds) {
  Scenario scenario = default_scenario();
  scenario.duration = 1;
  const auto strategy = load_strategy(FORAGE_SOURCE_DIR "/params/CPFA_u.yaml").strategy;
  std::map<std::string, int> drawn;
  for (std::uint64_t seed = 0; seed < 60; ++seed)
    ++drawn[run_trial(scenario, strategy, Distribution::jumble, seed).placed_distribution];
  EXPECT_EQ(drawn.size(), 3u);
  for (const auto& [name, count] : drawn) EXPECT_GT(count, 8) << name;
}

TEST(Mystery, KeepsOneDistributionForTheWholeRun) {
  Scenario scenario = default_scenario();
  const auto strategy = load_strategy(FORAGE_SOURCE_DIR "/params/CPFA_u.yaml").strategy;
  World world(scenario, strategy, Distribution::mystery, 5);
  const BasicDistribution first = world.current_distribution();
  while (!world.finished()) {
    world.run_until(world.tick() + 16 * 300);
    EXPECT_EQ(world.current_distribution(), first);
  }
  EXPECT_EQ(world.redistributions(), 0);
}

}  // namespace
}  // namespace forage::sim
