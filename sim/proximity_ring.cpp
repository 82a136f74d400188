#include "sim/proximity_ring.hpp"

#include <immintrin.h>

#include "sim/proximity_sensor.hpp"

namespace forage::sim {

// The three builds are the same source; which one runs changes the speed only.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) std::uint32_t cast_ring_at_disc(
    const RingRays& rays, double centre_x, double centre_y, double radius, double range,
    std::array<double, kRingRays>& hit) {
  return cast_ring_at_disc_rays(rays, centre_x, centre_y, radius, range, hit);
}

bool ring_vectors_available() {
  static const bool available = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
  return available;
}

namespace {

// cast_ring_at_disc_rays' operations in its order on eight rays at a time, the 24 rays' origins,
// directions and hits held in registers through every disc: std::max(d, 0.0) is (d < 0 ? 0 : d); -b
// flips the sign bit, as negation does; the comparisons are the ordered ones (false for NaN), as C++'s
// are.
__attribute__((target("avx512f,avx512dq"))) std::uint32_t cast_ring_at_discs_in_vectors(
    const RingRays& rays, const double* x, const double* y, const int* discs, int count, double radius, double range,
    std::array<double, kRingRays>& hit) {
  constexpr int kVectors = kRingRays / 8;
  __m512d origin_x[kVectors], origin_y[kVectors], direction_x[kVectors], direction_y[kVectors], nearest[kVectors];
  for (int v = 0; v < kVectors; ++v) {
    origin_x[v] = _mm512_load_pd(rays.origin_x.data() + 8 * v);
    origin_y[v] = _mm512_load_pd(rays.origin_y.data() + 8 * v);
    direction_x[v] = _mm512_load_pd(rays.direction_x.data() + 8 * v);
    direction_y[v] = _mm512_load_pd(rays.direction_y.data() + 8 * v);
    nearest[v] = _mm512_loadu_pd(hit.data() + 8 * v);
  }
  const __m512d radius_squared = _mm512_set1_pd(radius * radius), reach = _mm512_set1_pd(range);
  const __m512d zero = _mm512_setzero_pd(), sign = _mm512_set1_pd(-0.0);
  std::uint32_t changed = 0;
  for (int n = 0; n < count; ++n) {
    const auto disc = static_cast<std::size_t>(discs[n]);
    const __m512d centre_x = _mm512_set1_pd(x[disc]), centre_y = _mm512_set1_pd(y[disc]);
    for (int v = 0; v < kVectors; ++v) {
      const __m512d wx = _mm512_sub_pd(origin_x[v], centre_x), wy = _mm512_sub_pd(origin_y[v], centre_y);
      const __m512d c = _mm512_sub_pd(_mm512_add_pd(_mm512_mul_pd(wx, wx), _mm512_mul_pd(wy, wy)), radius_squared);
      const __m512d b = _mm512_add_pd(_mm512_mul_pd(wx, direction_x[v]), _mm512_mul_pd(wy, direction_y[v]));
      const __m512d discriminant = _mm512_sub_pd(_mm512_mul_pd(b, b), c);
      // sqrt(d < 0 ? 0 : d): a lane with d < 0 is zeroed instead of rooted (the root of 0 is 0).
      const __mmask8 not_negative = static_cast<__mmask8>(~_mm512_cmp_pd_mask(discriminant, zero, _CMP_LT_OQ));
      const __m512d along = _mm512_sub_pd(_mm512_xor_pd(b, sign), _mm512_maskz_sqrt_pd(not_negative, discriminant));
      __mmask8 nearer = _mm512_cmp_pd_mask(c, zero, _CMP_GE_OQ);
      nearer = _mm512_mask_cmp_pd_mask(nearer, b, zero, _CMP_LT_OQ);
      nearer = _mm512_mask_cmp_pd_mask(nearer, discriminant, zero, _CMP_GE_OQ);
      nearer = _mm512_mask_cmp_pd_mask(nearer, along, reach, _CMP_LE_OQ);
      nearer = _mm512_mask_cmp_pd_mask(nearer, along, nearest[v], _CMP_LT_OQ);
      nearest[v] = _mm512_mask_mov_pd(nearest[v], nearer, along);
      changed |= static_cast<std::uint32_t>(nearer) << (8 * v);
    }
  }
  for (int v = 0; v < kVectors; ++v) _mm512_storeu_pd(hit.data() + 8 * v, nearest[v]);
  return changed;
}

}  // namespace

std::uint32_t cast_ring_at_discs(const RingRays& rays, const double* x, const double* y, const int* discs, int count,
                                 double radius, double range, std::array<double, kRingRays>& hit) {
  if (ring_vectors_available()) return cast_ring_at_discs_in_vectors(rays, x, y, discs, count, radius, range, hit);
  std::uint32_t changed = 0;
  for (int n = 0; n < count; ++n) {
    const auto disc = static_cast<std::size_t>(discs[n]);
    changed |= cast_ring_at_disc(rays, x[disc], y[disc], radius, range, hit);
  }
  return changed;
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
