#include "sim/navigation.hpp"

#include <cmath>
#include <numbers>

#include "sim/length_bounds.hpp"

namespace forage::sim {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegreesPerRadian = 180.0 / kPi;
// Half-width of the cone ahead in which an obstacle makes the robot turn away.
constexpr double kAvoidanceConeDegrees = 37.5;
// tan(38 degrees): a reading steeper than this is outside the 37.5-degree
// cone by half a degree, far beyond atan2's rounding.
constexpr double kOutsideConeSlope = 0.7812856265067174;
// CPFA-ARGoS's turn-time estimate: arc length = 0.105 m x angle in degrees.
constexpr double kTurnArcPerDegree = 0.105;

}  // namespace

double signed_normalize(double angle) {
  if (angle >= -kPi && angle < kPi) return angle;
  angle = std::fmod(angle + kPi, 2 * kPi);
  if (angle < 0) angle += 2 * kPi;
  return angle - kPi;
}

void Navigation::set_target(Navigator& navigator, RobotIo& io, double x, double y) const {
  const double limit = settings_.target_limit;
  if (x > limit || x < -limit || y > limit || y < -limit) {
    x = io.x();
    y = io.y();
    turn_right(navigator, kAvoidanceConeDegrees);
  }
  navigator.target_x = x;
  navigator.target_y = y;
}

bool Navigation::at_target(const Navigator& navigator, const RobotIo& io) const {
  return length_below(navigator.target_x - io.x(), navigator.target_y - io.y(), settings_.arrival_tolerance);
}

void Navigation::avoid_collision(Navigator& navigator, RobotIo& io, ProximityVector reading) const {
  // Outside the cone for certain (the angle is 90 degrees or more, or clearly
  // beyond 37.5): the atan2 below would say so too, so it is skipped.
  if (reading.x <= 0.0 || std::abs(reading.y) > kOutsideConeSlope * reading.x) return;
  const double angle = std::atan2(reading.y, reading.x) * kDegreesPerRadian;
  if (angle < -kAvoidanceConeDegrees || angle > kAvoidanceConeDegrees) return;
  stop(navigator);
  navigator.has_pending = true;
  navigator.pending = Move::forward;
  navigator.pending_size = settings_.search_step;
  if (angle <= 0.0)
    turn_left(navigator, kAvoidanceConeDegrees - angle);
  else
    turn_right(navigator, kAvoidanceConeDegrees + angle);
  io.record_collision();
}

void Navigation::plan_next_move(Navigator& navigator, RobotIo& io) const {
  if (navigator.has_pending) {
    navigator.has_pending = false;
    take_up(navigator, navigator.pending, navigator.pending_size);
    return;
  }
  // Planned from rest; taken up on the next tick.
  navigator.has_pending = true;
  if (at_target(navigator, io)) {
    navigator.pending = Move::stop;
    navigator.pending_size = 0.0;
    return;
  }
  const double dx = navigator.target_x - io.x();
  const double dy = navigator.target_y - io.y();
  const double error = signed_normalize(io.heading() - std::atan2(dy, dx));
  if (error > settings_.heading_tolerance) {
    navigator.pending = Move::right;
    navigator.pending_size = error * kDegreesPerRadian;
  } else if (error < -settings_.heading_tolerance) {
    navigator.pending = Move::left;
    navigator.pending_size = -error * kDegreesPerRadian;
  } else {
    navigator.pending = Move::forward;
    navigator.pending_size = std::hypot(dx, dy);
  }
}

void Navigation::take_up(Navigator& navigator, Move move, double size) const {
  switch (move) {
    case Move::stop: stop(navigator); break;
    case Move::left: turn_left(navigator, size); break;
    case Move::right: turn_right(navigator, size); break;
    case Move::forward: drive(navigator, size); break;
    case Move::backward: drive(navigator, -size); break;
  }
}

int Navigation::turn_ticks(double degrees) const {
  const double arc_cm = kTurnArcPerDegree * degrees;  // CPFA-ARGoS mixes units here: 0.105 x degrees
  return static_cast<int>(std::ceil(settings_.ticks_per_second * arc_cm / (100.0 * settings_.rotation_speed)));
}

void Navigation::turn_left(Navigator& navigator, double degrees) const {
  if (degrees == 0.0) return stop(navigator);
  navigator.move = degrees > 0 ? Move::left : Move::right;
  navigator.ticks_left = turn_ticks(std::abs(degrees));
}

void Navigation::turn_right(Navigator& navigator, double degrees) const {
  if (degrees == 0.0) return stop(navigator);
  navigator.move = degrees > 0 ? Move::right : Move::left;
  navigator.ticks_left = turn_ticks(std::abs(degrees));
}

void Navigation::drive(Navigator& navigator, double metres) const {
  if (metres == 0.0) return stop(navigator);
  navigator.move = metres > 0 ? Move::forward : Move::backward;
  navigator.ticks_left = static_cast<int>(
      std::ceil(settings_.ticks_per_second * (100.0 * std::abs(metres)) / (100.0 * settings_.forward_speed)));
}

}  // namespace forage::sim
