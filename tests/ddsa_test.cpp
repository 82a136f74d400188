// DDSA (docs/model.md section 5): the leg formula, the interleaving of the N spirals
// (no retracing, neighbouring passes one gap apart, every point swept) and a
// swarm that finds every static resource given time.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "sim/ddsa_controller.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"
#include "sim/world.hpp"

namespace forage::sim {
namespace {

struct Segment {
  int robot;
  int leg;  // index along the robot's spiral, 0 = the way out of the nest
  std::array<double, 2> from, to;
};

std::vector<Segment> spiral_segments(int robots, double gap, double limit) {
  std::vector<Segment> segments;
  for (int number = 1; number <= robots; ++number) {
    std::array<double, 2> at{0.0, 0.0};
    int leg = 0;
    for (const auto& corner : ddsa_corners(number, robots, gap, limit)) {
      segments.push_back({number, leg++, at, corner});
      at = corner;
    }
  }
  return segments;
}

bool horizontal(const Segment& s) { return std::abs(s.from[1] - s.to[1]) < 1e-9; }

// Length of the common part of two axis-parallel segments (0 unless collinear).
double overlap(const Segment& a, const Segment& b) {
  const bool ha = horizontal(a), hb = horizontal(b);
  if (ha != hb) return 0.0;
  const int along = ha ? 0 : 1, across = ha ? 1 : 0;
  if (std::abs(a.from[across] - b.from[across]) > 1e-9) return 0.0;
  const double a_low = std::min(a.from[along], a.to[along]), a_high = std::max(a.from[along], a.to[along]);
  const double b_low = std::min(b.from[along], b.to[along]), b_high = std::max(b.from[along], b.to[along]);
  return std::max(0.0, std::min(a_high, b_high) - std::max(a_low, b_low));
}

double distance_to_segment(double x, double y, const Segment& s) {
  const double dx = s.to[0] - s.from[0], dy = s.to[1] - s.from[1];
  const double length2 = dx * dx + dy * dy;
  const double t = length2 > 0 ? std::clamp(((x - s.from[0]) * dx + (y - s.from[1]) * dy) / length2, 0.0, 1.0) : 0.0;
  return std::hypot(x - (s.from[0] + t * dx), y - (s.from[1] + t * dy));
}

TEST(Ddsa, LegLengthsFollowTheSpecFormula) {
  // Circuit 0: north = east = i, south = west = 2i.
  EXPECT_EQ(ddsa_leg_lengths(3, 24, 0), (std::array<std::int64_t, 4>{3, 3, 6, 6}));
  // Circuit j >= 1: north = east = 2i + (2j - 1) N, south = west = that + N.
  EXPECT_EQ(ddsa_leg_lengths(3, 24, 1), (std::array<std::int64_t, 4>{30, 30, 54, 54}));
  EXPECT_EQ(ddsa_leg_lengths(1, 4, 2), (std::array<std::int64_t, 4>{14, 14, 18, 18}));
}

// For N robots, each robot's passes along the four sides lie at distinct
// distances from the nest, and together they are every multiple of the gap:
// neighbouring passes are exactly one gap apart.
void expect_interleaved(int robots, double gap, double limit) {
  SCOPED_TRACE(testing::Message() << robots << " robots, gap " << gap << ", limit " << limit);
  const auto segments = spiral_segments(robots, gap, limit);

  // Every robot's first leg leaves the nest along x = 0 (the circuit 0
  // north leg of i gaps), so those share ground by construction; no other
  // pass of any robot retraces any other.
  for (std::size_t a = 0; a < segments.size(); ++a)
    for (std::size_t b = a + 1; b < segments.size(); ++b) {
      if (segments[a].leg == 0 && segments[b].leg == 0) continue;
      ASSERT_LT(overlap(segments[a], segments[b]), 1e-9)
          << "robot " << segments[a].robot << " leg " << segments[a].leg << " retraces robot " << segments[b].robot
          << " leg " << segments[b].leg;
    }

  // The distance of each pass from the nest, in gaps, per side of the square.
  // Side: 0 north side (eastward legs), 1 east side (southward), 2 south side
  // (westward), 3 west side (northward legs after the first).
  std::array<std::map<long, int>, 4> owner;  // distance in gaps -> robot
  for (const auto& s : segments) {
    if (s.leg == 0) continue;
    const int side = (s.leg + 3) % 4;
    const double across = horizontal(s) ? s.from[1] : s.from[0];
    const long distance = std::lround(std::abs(across) / gap);
    ASSERT_NEAR(std::abs(across), distance * gap, 1e-9) << "pass off the gap lattice";
    const auto [it, inserted] = owner[side].emplace(distance, s.robot);
    EXPECT_TRUE(inserted) << "side " << side << " distance " << distance << " gaps: robots " << it->second
                          << " and " << s.robot;
  }
  for (int side = 0; side < 4; ++side) {
    ASSERT_FALSE(owner[side].empty());
    long expected = 1;
    for (const auto& [distance, robot] : owner[side]) {
      EXPECT_EQ(distance, expected) << "side " << side << ": a gap between passes (robot " << robot << ")";
      expected = distance + 1;
    }
    // The passes reach the walls.
    EXPECT_GE((expected - 1) * gap + gap, limit) << "side " << side;
  }
}

TEST(Ddsa, SpiralsOfDifferentRobotsInterleaveWithoutRetracing) {
  expect_interleaved(4, 0.16, 3.0);
  expect_interleaved(24, 0.16, 15.0);
  expect_interleaved(7, 0.2, 4.1);
}

TEST(Ddsa, TogetherTheSpiralsSweepEveryPlaceAResourceCanBe) {
  const Scenario scenario = [] {
    Scenario s;
    s.arena_size = 6.0;
    s.robots = 4;
    return s;
  }();
  const double gap = DdsaSettings{}.searcher_gap;
  const auto segments = spiral_segments(scenario.robots, gap, scenario.half_size());
  const double reach = scenario.half_size() - scenario.resource_wall_margin;
  double worst = 0.0;
  for (double x = -reach; x <= reach + 1e-9; x += 0.025)
    for (double y = -reach; y <= reach + 1e-9; y += 0.025) {
      double nearest = 1e9;
      for (const auto& s : segments) nearest = std::min(nearest, distance_to_segment(x, y, s));
      worst = std::max(worst, nearest);
    }
  // Along a side no point is farther than gap / 2 from a pass; the farthest
  // points are just outside a ring's corner, on the diagonal: t gaps out from
  // the inner corner (distance t sqrt 2) and 1 - t from the outer ring, worst
  // at t = 1 / (1 + sqrt 2), i.e. (2 - sqrt 2) gap = 0.586 gap.
  EXPECT_GE(worst, gap / 2);
  EXPECT_LE(worst, (2 - std::sqrt(2.0)) * gap + 1e-9);
  EXPECT_LT(worst, scenario.pickup_range);
}

TEST(Ddsa, SwarmFindsEveryStaticResourceGivenTime) {
  Scenario scenario;
  scenario.robots = 4;
  scenario.start_columns = 2;
  scenario.start_rows = 2;
  scenario.arena_size = 6.0;
  scenario.resources = 60;
  scenario.duration = 3600.0;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    World world(scenario, Strategy{DdsaSettings{}}, Distribution::uniform, seed);
    world.run_to_end();
    // The run ends when the last resource is picked up (as ARGoS's does), so
    // up to one per robot may still be on its way home.
    EXPECT_EQ(world.resources().remaining(), 0);
    EXPECT_GE(world.resources_delivered(), scenario.resources - scenario.robots);
    EXPECT_LT(world.tick(), world.scenario().total_ticks()) << "the swarm should finish well before the end";
  }
}

TEST(Ddsa, SwarmFindsEveryClusteredResourceToo) {
  Scenario scenario;
  scenario.robots = 4;
  scenario.start_columns = 2;
  scenario.start_rows = 2;
  scenario.arena_size = 6.0;
  scenario.resources = 64;
  scenario.duration = 3600.0;
  World world(scenario, Strategy{DdsaSettings{}}, Distribution::clustered, 11);
  world.run_to_end();
  EXPECT_EQ(world.resources().remaining(), 0);
  EXPECT_GE(world.resources_delivered(), scenario.resources - scenario.robots);
}

}  // namespace
}  // namespace forage::sim
