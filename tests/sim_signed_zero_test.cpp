// A zero times a heading's cosine or sine, by their signs alone (sim/signed_zero.hpp):
// the product of std::cos and std::sin to the bit, at the edges of [-pi, pi] and
// the quarter turns, and at random headings.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "sim/signed_zero.hpp"

namespace forage::sim {
namespace {

std::uint64_t bits(double value) { return std::bit_cast<std::uint64_t>(value); }

void expect_products_of_sines(double heading) {
  for (const double zero : {0.0, -0.0}) {
    EXPECT_EQ(bits(zero_times_cos(zero, heading)), bits(zero * std::cos(heading))) << heading << " " << zero;
    EXPECT_EQ(bits(zero_times_sin(zero, heading)), bits(zero * std::sin(heading))) << heading << " " << zero;
  }
}

TEST(SignedZero, TheEdgesOfEachQuadrant) {
  constexpr double kPi = std::numbers::pi;
  std::vector<double> edges = {0.0, -0.0, 4.9e-324, -4.9e-324, 1e-300, -1e-300};
  for (const double edge : {kPi / 2, -kPi / 2, kPi, -kPi}) {
    double heading = edge;
    for (int step = 0; step < 8; ++step) heading = std::nextafter(heading, 0.0);
    for (int step = 0; step < 16 && std::abs(heading) <= kPi; ++step) {
      edges.push_back(heading);
      heading = std::nextafter(heading, 2 * edge);
    }
  }
  for (const double heading : edges) expect_products_of_sines(heading);
  // The claims the helpers rest on.
  EXPECT_GT(std::cos(kPi / 2), 0.0);
  EXPECT_LT(std::cos(std::nextafter(kPi / 2, 2.0)), 0.0);
  EXPECT_GT(std::sin(kPi), 0.0);
}

TEST(SignedZero, RandomHeadings) {
  std::mt19937_64 random(29);
  std::uniform_real_distribution<double> heading(-std::numbers::pi, std::numbers::pi);
  for (int trial = 0; trial < 200000; ++trial) expect_products_of_sines(heading(random));
}

}  // namespace
}  // namespace forage::sim
