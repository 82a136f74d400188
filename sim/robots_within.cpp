#include "sim/robots_within.hpp"

#include <immintrin.h>

#include <algorithm>
#include <bit>
#include <limits>

namespace forage::sim {

namespace {

constexpr std::uint64_t kInfinityBits = std::bit_cast<std::uint64_t>(std::numeric_limits<double>::infinity());

bool vectors_available() {
  static const bool available = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
                                __builtin_cpu_supports("avx512vl");
  return available;
}

// Eight robots a vector; the lanes past the count and self's own lane take no part. The closest distance is
// an unsigned minimum of the squares' bits: squares are never negative (nor -0, nor NaN), and non-negative
// doubles order as their bits do.
__attribute__((target("avx512f,avx512dq,avx512vl"))) RobotsWithin robots_within_in_vectors(
    const double* x, const double* y, int count, int self, double reach_squared) {
  const __m512d own_x = _mm512_set1_pd(x[self]), own_y = _mm512_set1_pd(y[self]);
  const __m512d reach = _mm512_set1_pd(reach_squared);
  __m512i closest = _mm512_set1_epi64(static_cast<long long>(kInfinityBits));
  std::uint64_t robots = 0;
  for (int j = 0; j < count; j += 8) {
    const unsigned in_count = count - j >= 8 ? 0xffu : (1u << (count - j)) - 1;
    const unsigned not_self = self >= j && self < j + 8 ? ~(1u << (self - j)) : 0xffu;
    const auto lanes = static_cast<__mmask8>(in_count & not_self);
    const __m512d dx = _mm512_sub_pd(_mm512_maskz_loadu_pd(lanes, x + j), own_x);
    const __m512d dy = _mm512_sub_pd(_mm512_maskz_loadu_pd(lanes, y + j), own_y);
    const __m512d squared = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
    closest = _mm512_mask_min_epu64(closest, lanes, closest, _mm512_castpd_si512(squared));
    robots |= static_cast<std::uint64_t>(_mm512_mask_cmp_pd_mask(lanes, squared, reach, _CMP_LT_OQ)) << j;
  }
  // The eight lanes' minimum in halves: 8 -> 4 -> 2 -> 1.
  const __m256i low = _mm512_maskz_extracti64x4_epi64(0xf, closest, 0);
  const __m256i four = _mm256_min_epu64(low, _mm512_maskz_extracti64x4_epi64(0xf, closest, 1));
  const __m128i two = _mm_min_epu64(_mm256_castsi256_si128(four), _mm256_extracti128_si256(four, 1));
  const __m128i one = _mm_min_epu64(two, _mm_unpackhi_epi64(two, two));
  return {robots, std::bit_cast<double>(static_cast<std::uint64_t>(_mm_cvtsi128_si64(one)))};
}

}  // namespace

RobotsWithin robots_within_one_by_one(const double* x, const double* y, int count, int self, double reach_squared) {
  const double own_x = x[self], own_y = y[self];
  std::uint64_t closest = kInfinityBits, robots = 0;
  for (int j = 0; j < count; ++j) {
    const double squared = (x[j] - own_x) * (x[j] - own_x) + (y[j] - own_y) * (y[j] - own_y);
    const bool other = j != self;
    closest = std::min(closest, other ? std::bit_cast<std::uint64_t>(squared) : kInfinityBits);
    robots |= static_cast<std::uint64_t>(other & (squared < reach_squared)) << j;
  }
  return {robots, std::bit_cast<double>(closest)};
}

RobotsWithin robots_within(const double* x, const double* y, int count, int self, double reach_squared) {
  if (vectors_available()) return robots_within_in_vectors(x, y, count, self, reach_squared);
  return robots_within_one_by_one(x, y, count, self, reach_squared);
}

}  // namespace forage::sim
