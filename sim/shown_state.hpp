#pragma once
// The four robot states that pictures, videos, replay files and the browser
// viewer colour robots by: the controller's activity (sim::Activity, what an
// ARGoS robot's LED would show) folded into what a watcher asks of a robot,
// with a carried resource first. Replay files store the value as a u8
// (docs/replay-format.md), so the numbers must not change.
#include <cstdint>

#include "sim/controller.hpp"

namespace forage::sim {

enum class ShownState : std::uint8_t { searching = 0, travelling = 1, returning = 2, carrying = 3 };
constexpr int kShownStates = 4;

constexpr ShownState shown_state(Activity activity, bool carrying) {
  if (carrying) return ShownState::carrying;
  switch (activity) {
    case Activity::searching:
    case Activity::surveying:
      return ShownState::searching;
    case Activity::returning:  // empty-handed: a CPFA robot that gave up
      return ShownState::returning;
    case Activity::departing:
    case Activity::idle:
      break;
  }
  return ShownState::travelling;
}

}  // namespace forage::sim
