#pragma once
// A zero times the cosine or sine of a heading, without computing either: only
// their signs reach the product, and on [-pi, pi] the signs are known. A robot
// turning in place commands a zero velocity along its heading, and so needs
// no sincos while it turns (the zero's sign is kept to the bit, as everything).
#include <cmath>
#include <numbers>

namespace forage::sim {

// zero * cos(heading) for heading in [-pi, pi]: the cosine is negative exactly
// beyond the double nearest pi / 2, which lies below pi / 2 (its cosine is
// +6.1e-17), and never zero.
inline double zero_times_cos(double zero, double heading) {
  return std::abs(heading) > std::numbers::pi / 2 ? -zero : zero;
}

// zero * sin(heading) for heading in [-pi, pi]: the sine has the heading's
// sign, zeros included (sin(-0) = -0; sin(pi) = +1.2e-16 for the double
// nearest pi, which lies below it).
inline double zero_times_sin(double zero, double heading) { return std::signbit(heading) ? -zero : zero; }

}  // namespace forage::sim
