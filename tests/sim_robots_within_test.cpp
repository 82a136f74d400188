// A small swarm's neighbours (sim/robots_within.hpp): every robot other than
// the one looking whose squared distance is below the reach's square, and the
// nearest one's squared distance, from the machine's widest path and from the
// one-by-one path alike, to the bit.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "sim/robots_within.hpp"

namespace forage::sim {
namespace {

// What a look computed robot by robot before: its expression, its comparison.
RobotsWithin robot_by_robot(const std::vector<double>& x, const std::vector<double>& y, int self,
                            double reach_squared) {
  RobotsWithin expected;
  expected.closest_squared = std::numeric_limits<double>::infinity();
  for (int j = 0; j < static_cast<int>(x.size()); ++j) {
    if (j == self) continue;
    const double ox = x[static_cast<std::size_t>(j)], oy = y[static_cast<std::size_t>(j)];
    const double own_x = x[static_cast<std::size_t>(self)], own_y = y[static_cast<std::size_t>(self)];
    const double squared = (ox - own_x) * (ox - own_x) + (oy - own_y) * (oy - own_y);
    expected.closest_squared = std::min(expected.closest_squared, squared);
    if (squared < reach_squared) expected.robots |= std::uint64_t{1} << j;
  }
  return expected;
}

// Swarms of every size the mask can name, packed so that some robots are within reach and some are not,
// with robots at the looking robot's own place and others exactly at the reach.
TEST(RobotsWithin, NameEveryOtherRobotCloserThanTheReachAndTheNearestToTheBit) {
  std::mt19937_64 random(20261221);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int within = 0, at_the_reach = 0, on_top = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const int count = 1 + trial % kRobotsWithinLimit;
    const double side = 0.2 + 3 * unit(random);
    std::vector<double> x(static_cast<std::size_t>(count)), y(x.size());
    for (std::size_t j = 0; j < x.size(); ++j) x[j] = side * unit(random) - 7, y[j] = side * unit(random) + 3;
    const int self = static_cast<int>(random() % static_cast<std::uint64_t>(count));
    const auto own = static_cast<std::size_t>(self);
    if (count > 2 && trial % 5 == 0) {
      const std::size_t other = (own + 1) % x.size();
      x[other] = x[own], y[other] = y[own];  // two bodies at one place: distance zero
      ++on_top;
    }
    double reach_squared = 0.27 * 0.27;
    if (count > 1 && trial % 3 == 0) {
      // The reach exactly at some robot's squared distance: it is not within (the comparison is strict).
      const std::size_t other = (own + x.size() - 1) % x.size();
      reach_squared = (x[other] - x[own]) * (x[other] - x[own]) + (y[other] - y[own]) * (y[other] - y[own]);
      ++at_the_reach;
    }
    const RobotsWithin expected = robot_by_robot(x, y, self, reach_squared);
    within += std::popcount(expected.robots);
    // Past the swarm's end, robots at the looking robot's place: not to be seen.
    for (int past = 0; past < 8; ++past) x.push_back(x[own]), y.push_back(y[own]);
    for (const RobotsWithin& found : {robots_within(x.data(), y.data(), count, self, reach_squared),
                                      robots_within_one_by_one(x.data(), y.data(), count, self, reach_squared)}) {
      ASSERT_EQ(found.robots, expected.robots) << "trial " << trial << ", " << count << " robots";
      ASSERT_EQ(std::bit_cast<std::uint64_t>(found.closest_squared),
                std::bit_cast<std::uint64_t>(expected.closest_squared))
          << "trial " << trial << ", " << count << " robots";
    }
  }
  EXPECT_GT(within, 20000);
  EXPECT_GT(at_the_reach, 5000);
  EXPECT_GT(on_top, 3000);
}

TEST(RobotsWithin, ARobotAloneHasNoOneWithinAndNoNearest) {
  const double x = 1.5, y = -2.0;
  for (const RobotsWithin& found : {robots_within(&x, &y, 1, 0, 1.0), robots_within_one_by_one(&x, &y, 1, 0, 1.0)}) {
    EXPECT_EQ(found.robots, 0u);
    EXPECT_EQ(found.closest_squared, std::numeric_limits<double>::infinity());
  }
}

}  // namespace
}  // namespace forage::sim
