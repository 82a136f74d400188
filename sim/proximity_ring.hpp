#pragma once
// The foot-bot's 24 proximity rays cast at once against one disc: the same
// arithmetic as ray_to_disc (sim/proximity_sensor.hpp), ray by ray, with no
// branch, so the compiler runs the rays in vector registers. Every operation
// is an IEEE multiplication, addition, comparison or square root, correctly
// rounded in vector units as in scalar ones (the build forbids contracting
// them into fused multiply-adds), so each ray's distance is the scalar one's
// to the bit on any instruction set.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace forage::sim {

inline constexpr int kRingRays = 24;

// One look's rays in the world frame: each sensor's ray starts on the rim.
struct RingRays {
  alignas(64) std::array<double, kRingRays> origin_x, origin_y, direction_x, direction_y;
};

// Each ray's nearest hit so far (infinity: none), updated with the disc of
// `radius` centred at (centre_x, centre_y) where the ray meets it within
// `range` and nearer than before; returns the rays whose hit changed (bit k:
// ray k), so the rays that see anything are the union over a look. Built for
// the machine's widest vectors (AVX-512, AVX2, or the baseline's SSE2), the
// one chosen when the program starts.
std::uint32_t cast_ring_at_disc(const RingRays& rays, double centre_x, double centre_y, double radius, double range,
                       std::array<double, kRingRays>& hit);

// cast_ring_at_disc at each of `count` discs of `radius`, disc n centred at (x[discs[n]], y[discs[n]]),
// in that order; returns the rays whose hit changed at any of them. With AVX-512 (chosen when the program
// starts) the rays and their hits stay in vector registers through all the discs; without, one
// cast_ring_at_disc after another.
std::uint32_t cast_ring_at_discs(const RingRays& rays, const double* x, const double* y, const int* discs, int count,
                                 double radius, double range, std::array<double, kRingRays>& hit);
// Whether cast_ring_at_discs runs on AVX-512 on this machine.
bool ring_vectors_available();

// The ring's rays of a robot at (x, y) heading (heading_x, heading_y): sensor_ray of each sensor k,
// pointing along sensors[k] in the robot's frame, from the rim of a body of `radius`; all 24 at once.
void build_ring_rays(double x, double y, double heading_x, double heading_y,
                     const std::array<std::array<double, 2>, kRingRays>& sensors, double radius, RingRays& rays);
// Each sensor's reading of its nearest hit (footbot_proximity_reading; infinity, no hit, reads 0), all 24
// at once, without a branch on the saturation.
void ring_readings(const std::array<double, kRingRays>& hit, std::array<double, kRingRays>& reading);

// The body of every build of cast_ring_at_disc, for the compiler to vectorise
// (and for the tests, built for the baseline instruction set).
inline std::uint32_t cast_ring_at_disc_rays(const RingRays& rays, double centre_x, double centre_y, double radius,
                                            double range, std::array<double, kRingRays>& hit) {
  const double radius_squared = radius * radius;
  std::uint32_t changed = 0;
  for (int k = 0; k < kRingRays; ++k) {
    // ray_to_disc's expressions in its order; a ray that starts inside the disc, points away from it or
    // passes it by leaves its hit as it was.
    const double wx = rays.origin_x[k] - centre_x, wy = rays.origin_y[k] - centre_y;
    const double c = wx * wx + wy * wy - radius_squared;
    const double b = wx * rays.direction_x[k] + wy * rays.direction_y[k];
    const double discriminant = b * b - c;
    const double along = -b - std::sqrt(std::max(discriminant, 0.0));
    // & rather than &&: no branch, so the rays stay in one vector.
    const bool nearer = (c >= 0) & (b < 0) & (discriminant >= 0) & (along <= range) & (along < hit[k]);
    hit[k] = nearer ? along : hit[k];
    changed |= static_cast<std::uint32_t>(nearer) << k;
  }
  return changed;
}

}  // namespace forage::sim
