#include "sim/proximity_ring.hpp"

namespace forage::sim {

// The three builds are the same source; which one runs changes the speed only.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) std::uint32_t cast_ring_at_disc(
    const RingRays& rays, double centre_x, double centre_y, double radius, double range,
    std::array<double, kRingRays>& hit) {
  return cast_ring_at_disc_rays(rays, centre_x, centre_y, radius, range, hit);
}

}  // namespace forage::sim
