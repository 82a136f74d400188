#include "sim/proximity_ring.hpp"

#include "sim/proximity_sensor.hpp"

namespace forage::sim {

// The three builds are the same source; which one runs changes the speed only.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) std::uint32_t cast_ring_at_disc(
    const RingRays& rays, double centre_x, double centre_y, double radius, double range,
    std::array<double, kRingRays>& hit) {
  return cast_ring_at_disc_rays(rays, centre_x, centre_y, radius, range, hit);
}

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void build_ring_rays(
    double x, double y, double heading_x, double heading_y, const std::array<std::array<double, 2>, kRingRays>& sensors,
    double radius, RingRays& rays) {
  for (std::size_t k = 0; k < kRingRays; ++k) {
    const SensorRay ray = sensor_ray(x, y, heading_x, heading_y, sensors[k][0], sensors[k][1], radius);
    rays.origin_x[k] = ray.origin_x, rays.origin_y[k] = ray.origin_y;
    rays.direction_x[k] = ray.direction_x, rays.direction_y[k] = ray.direction_y;
  }
}

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void ring_readings(
    const std::array<double, kRingRays>& hit, std::array<double, kRingRays>& reading) {
  for (std::size_t k = 0; k < kRingRays; ++k) reading[k] = footbot_proximity_reading(hit[k]);
}

}  // namespace forage::sim
