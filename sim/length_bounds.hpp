#pragma once
// hypot's comparisons, without hypot where they are settled already: a sum of
// two rounded squares is within a few units in the last place of the exact
// one, and hypot within one unit of the exact length, so a squared length
// 1e-12 (relatively) past a bound's square decides the comparison as hypot
// would. The step calls hypot only where it may decide.
#include <cmath>

namespace forage::sim {

constexpr double kClearlyOutside = 1 + 1e-12, kClearlyInside = 1 - 1e-12;

// hypot(dx, dy) < bound.
inline bool length_below(double dx, double dy, double bound) {
  const double squared = dx * dx + dy * dy, bound_squared = bound * bound;
  if (squared < bound_squared * kClearlyInside) return true;
  if (squared > bound_squared * kClearlyOutside) return false;
  return std::hypot(dx, dy) < bound;
}

}  // namespace forage::sim
