#pragma once
// A small swarm's neighbours, found by reading every robot's position: which
// robots are within a reach of one of them, and how near the nearest is. The
// world's fast engine keeps no robot index for a small swarm (sim/world.hpp)
// and asks this at its looks and for its contact candidates. The squared
// distance is (x[j] - x[self])^2 + (y[j] - y[self])^2 in that order, the
// look's own expression; with AVX-512 eight robots are measured at once,
// each lane's multiplications and additions correctly rounded as scalar ones
// are (the build forbids fused multiply-adds), so the answer is the same to
// the bit on any machine.
#include <cstdint>

namespace forage::sim {

inline constexpr int kRobotsWithinLimit = 64;  // robots a mask can name

struct RobotsWithin {
  std::uint64_t robots = 0;     // bit j: robot j (not self) has its squared distance below the reach's square
  double closest_squared = 0;   // the least squared distance to a robot other than self (infinity: none)
};

// Robots 0 .. count - 1 (count at most kRobotsWithinLimit) at (x[j], y[j]), seen from robot `self`.
RobotsWithin robots_within(const double* x, const double* y, int count, int self, double reach_squared);

// The same, robot after robot in scalar registers (what a machine without AVX-512 runs; the tests compare
// the two).
RobotsWithin robots_within_one_by_one(const double* x, const double* y, int count, int self, double reach_squared);

}  // namespace forage::sim
