// The ring's 24 rays cast at once (sim/proximity_ring.hpp) against ray_to_disc
// ray by ray: the same hits to the bit, on this machine's widest build and on
// the baseline build of the same body; the rays built and the readings taken
// all 24 at once against sensor_ray and footbot_proximity_reading, to the bit.
#include <gtest/gtest.h>

#include <bit>
#include <cstdio>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "sim/proximity_ring.hpp"
#include "sim/proximity_sensor.hpp"

namespace forage::sim {
namespace {

constexpr double kRadius = 0.085, kRange = 0.1;

RingRays rays_of(double x, double y, double heading) {
  RingRays rays;
  const double ux0 = std::cos(heading), uy0 = std::sin(heading);
  for (int k = 0; k < kRingRays; ++k) {
    const double angle = 7.5 * std::numbers::pi / 180 + k * std::numbers::pi / 12;
    const SensorRay ray = sensor_ray(x, y, ux0, uy0, std::cos(angle), std::sin(angle), kRadius);
    rays.direction_x[k] = ray.direction_x, rays.direction_y[k] = ray.direction_y;
    rays.origin_x[k] = ray.origin_x, rays.origin_y[k] = ray.origin_y;
  }
  return rays;
}

// What the reference engine's cast_ray does, one ray at a time: the rays whose hit changed.
std::uint32_t cast_one_by_one(const RingRays& rays, double cx, double cy, std::array<double, kRingRays>& hit) {
  std::uint32_t changed = 0;
  for (int k = 0; k < kRingRays; ++k) {
    const double along = ray_to_disc(rays.origin_x[k], rays.origin_y[k], rays.direction_x[k], rays.direction_y[k],
                                     cx, cy, kRadius);
    if (along > kRange || along >= hit[k]) continue;
    hit[k] = along;
    changed |= 1u << k;
  }
  return changed;
}

TEST(ProximityRing, EveryRayHitsWhereRayToDiscSaysToTheBit) {
  std::mt19937_64 random(20261220);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int hits = 0, inside = 0, misses = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double x = 10 * unit(random) - 5, y = 10 * unit(random) - 5, heading = 2 * std::numbers::pi * unit(random);
    const RingRays rays = rays_of(x, y, heading);
    std::array<double, kRingRays> expected, widest, baseline;
    expected.fill(std::numeric_limits<double>::infinity());
    widest = baseline = expected;
    // Three neighbours each: from overlapping bodies (rays starting inside) to out of range.
    for (int neighbour = 0; neighbour < 3; ++neighbour) {
      const double distance = 0.05 + 0.3 * unit(random), bearing = 2 * std::numbers::pi * unit(random);
      const double cx = x + distance * std::cos(bearing), cy = y + distance * std::sin(bearing);
      const std::uint32_t changed = cast_one_by_one(rays, cx, cy, expected);
      EXPECT_EQ(cast_ring_at_disc(rays, cx, cy, kRadius, kRange, widest), changed);
      EXPECT_EQ(cast_ring_at_disc_rays(rays, cx, cy, kRadius, kRange, baseline), changed);
      inside += distance < 2 * kRadius;
    }
    for (int k = 0; k < kRingRays; ++k) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(widest[k]), std::bit_cast<std::uint64_t>(expected[k])) << trial << " " << k;
      ASSERT_EQ(std::bit_cast<std::uint64_t>(baseline[k]), std::bit_cast<std::uint64_t>(expected[k])) << trial << " " << k;
      (std::isinf(expected[k]) ? misses : hits) += 1;
    }
  }
  // The cases covered: rays that hit, rays that miss, bodies pressed together.
  EXPECT_GT(hits, 10000);
  EXPECT_GT(misses, 100000);
  EXPECT_GT(inside, 5000);
}

// A look's neighbours all at once (with AVX-512 the rays and hits stay in registers) against one disc after
// another, from none to more than a look keeps, bodies pressed into the robot and each other included.
TEST(ProximityRing, RaysCastAtManyDiscsAtOnceHitAsDiscByDiscToTheBit) {
  std::mt19937_64 random(20261223);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> xs(40), ys(40);
  std::vector<int> discs(20);
  int hits = 0, misses = 0, changed_rays = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    const double x = 10 * unit(random) - 5, y = 10 * unit(random) - 5, heading = 2 * std::numbers::pi * unit(random);
    const RingRays rays = rays_of(x, y, heading);
    for (std::size_t k = 0; k < xs.size(); ++k) {
      const double distance = 0.05 + 0.25 * unit(random), bearing = 2 * std::numbers::pi * unit(random);
      xs[k] = x + distance * std::cos(bearing), ys[k] = y + distance * std::sin(bearing);
    }
    const int count = trial % 21;
    for (int n = 0; n < count; ++n) discs[static_cast<std::size_t>(n)] = static_cast<int>(random() % xs.size());
    std::array<double, kRingRays> expected, at_once;
    expected.fill(std::numeric_limits<double>::infinity());
    if (trial % 3 == 0) expected[random() % kRingRays] = 0.02 * unit(random);  // a hit from before
    at_once = expected;
    std::uint32_t changed = 0;
    for (int n = 0; n < count; ++n) {
      const auto disc = static_cast<std::size_t>(discs[static_cast<std::size_t>(n)]);
      changed |= cast_one_by_one(rays, xs[disc], ys[disc], expected);
    }
    ASSERT_EQ(cast_ring_at_discs(rays, xs.data(), ys.data(), discs.data(), count, kRadius, kRange, at_once), changed)
        << trial;
    for (int k = 0; k < kRingRays; ++k) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(at_once[k]), std::bit_cast<std::uint64_t>(expected[k])) << trial << " " << k;
      (std::isinf(expected[k]) ? misses : hits) += 1;
    }
    changed_rays += std::popcount(changed);
  }
  EXPECT_GT(hits, 20000);
  EXPECT_GT(misses, 20000);
  EXPECT_GT(changed_rays, 20000);
  std::printf("cast_ring_at_discs on %s\n", ring_vectors_available() ? "AVX-512" : "one disc at a time");
}

TEST(ProximityRing, ARayStartingInsideTheDiscOrPointingAwaySeesNothing) {
  const RingRays rays = rays_of(0, 0, 0);
  std::array<double, kRingRays> hit;
  hit.fill(std::numeric_limits<double>::infinity());
  // A disc centred on sensor 0's origin: that ray starts inside it.
  EXPECT_EQ(cast_ring_at_disc_rays(rays, rays.origin_x[0], rays.origin_y[0], 0.01, kRange, hit), 0u);
  EXPECT_TRUE(std::isinf(hit[0]));
  // A disc straight ahead, 5 cm past the rim of sensor 0's ray: only rays towards it hit, the nearest first.
  const double cx = rays.origin_x[0] + (0.05 + kRadius) * rays.direction_x[0];
  const double cy = rays.origin_y[0] + (0.05 + kRadius) * rays.direction_y[0];
  hit.fill(std::numeric_limits<double>::infinity());
  const std::uint32_t seen = cast_ring_at_disc(rays, cx, cy, kRadius, kRange, hit);
  EXPECT_NE(seen & 1u, 0u);
  EXPECT_EQ(seen & (1u << 12), 0u);
  EXPECT_NEAR(hit[0], 0.05, 1e-12);
  EXPECT_TRUE(std::isinf(hit[12]));  // the sensor opposite
  // A nearer hit is kept; a farther one does not replace it.
  std::array<double, kRingRays> nearer = hit;
  nearer[0] = 0.01;
  EXPECT_EQ(cast_ring_at_disc(rays, cx, cy, kRadius, kRange, nearer) & 1u, 0u);
  EXPECT_EQ(nearer[0], 0.01);
  EXPECT_EQ(nearer[1], hit[1]);
}

TEST(ProximityRing, RaysBuiltAtOnceAreSensorRaysToTheBit) {
  std::mt19937_64 random(20261221);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::array<std::array<double, 2>, kRingRays> sensors;
  for (std::size_t k = 0; k < kRingRays; ++k) {
    const double angle = 7.5 * std::numbers::pi / 180 + static_cast<double>(k) * std::numbers::pi / 12;
    sensors[k] = {std::cos(angle), std::sin(angle)};
  }
  for (int trial = 0; trial < 2000; ++trial) {
    const double x = 100 * unit(random) - 50, y = 100 * unit(random) - 50, heading = 2 * std::numbers::pi * unit(random);
    const double hx = std::cos(heading), hy = std::sin(heading);
    RingRays rays;
    build_ring_rays(x, y, hx, hy, sensors, kRadius, rays);
    for (std::size_t k = 0; k < kRingRays; ++k) {
      const SensorRay ray = sensor_ray(x, y, hx, hy, sensors[k][0], sensors[k][1], kRadius);
      ASSERT_EQ(std::bit_cast<std::uint64_t>(rays.origin_x[k]), std::bit_cast<std::uint64_t>(ray.origin_x));
      ASSERT_EQ(std::bit_cast<std::uint64_t>(rays.origin_y[k]), std::bit_cast<std::uint64_t>(ray.origin_y));
      ASSERT_EQ(std::bit_cast<std::uint64_t>(rays.direction_x[k]), std::bit_cast<std::uint64_t>(ray.direction_x));
      ASSERT_EQ(std::bit_cast<std::uint64_t>(rays.direction_y[k]), std::bit_cast<std::uint64_t>(ray.direction_y));
    }
  }
}

TEST(ProximityRing, ReadingsTakenAtOnceAreEachSensorsToTheBit) {
  std::mt19937_64 random(20261222);
  std::uniform_real_distribution<double> along(0.0, 0.1), near_saturation(0.0098, 0.0100);
  int saturated = 0, falling = 0, none = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    std::array<double, kRingRays> hit, reading;
    for (auto& distance : hit) {
      const auto kind = random() % 4;
      distance = kind == 0   ? std::numeric_limits<double>::infinity()
                 : kind == 1 ? near_saturation(random)
                             : along(random);
    }
    hit[0] = 0.009889556;  // the saturation's edge itself
    ring_readings(hit, reading);
    for (std::size_t k = 0; k < kRingRays; ++k) {
      const double expected = footbot_proximity_reading(hit[k]);
      ASSERT_EQ(std::bit_cast<std::uint64_t>(reading[k]), std::bit_cast<std::uint64_t>(expected)) << hit[k];
      (std::isinf(hit[k]) ? none : expected == 1.0 ? saturated : falling) += 1;
    }
  }
  EXPECT_GT(saturated, 10000);
  EXPECT_GT(falling, 40000);
  EXPECT_GT(none, 20000);
}

}  // namespace
}  // namespace forage::sim
