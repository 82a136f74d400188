#pragma once
// How a CPFA-ARGoS robot gets to a target: the movement layer that
// CPFA-ARGoS's and DDSA-ARGoS's controllers share (their BaseController),
// re-implemented from its behaviour. It is controller code: it reads the
// robot's positioning and proximity sensors and sets its wheels.
//
// A target is reached by a sequence of moves, each planned from rest: turn in
// place towards the target when the heading is off by more than the heading
// tolerance, otherwise drive the whole distance straight. A move lasts a
// number of ticks computed up front and is not re-planned on the way, so
// moves overshoot and undershoot as CPFA-ARGoS's do (docs/model.md,
// "Motion"):
//   - a drive of d metres lasts ceil(ticks_per_second * d / forward_speed) ticks;
//   - a turn of a degrees lasts ceil(ticks_per_second * 0.105 * a /
//     (100 * rotation_speed)) ticks (CPFA-ARGoS's arc-length estimate: 0.105 m
//     times the angle in degrees), which turns about 0.86 a at the foot-bot's
//     real turning rate;
//   - when a move's ticks run out the wheels keep their speed one more tick,
//     then stop for a tick while the next move is planned, and one more while
//     it is taken up.
// Every tick, before moving, the robot checks its proximity ring: when the
// summed reading points within 37.5 degrees of straight ahead it turns away
// (37.5 degrees plus the obstacle's angle) and then drives one search step.
#include <cstdint>

#include "sim/controller.hpp"

namespace forage::sim {

// ARGoS's SignedNormalize: the angle in [-pi, pi).
double signed_normalize(double angle);

struct NavigationSettings {
  int ticks_per_second = 16;
  double forward_speed = 0.16;      // m/s, wheel speed driving straight
  double rotation_speed = 0.08;     // m/s, wheel speed turning in place
  double search_step = 0.08;        // m driven after an avoidance turn
  double arrival_tolerance = 0.05;  // m: at the target when closer than this
  double heading_tolerance = 0.1;   // rad: drive straight when the heading is off by less
  double target_limit = 14.915;     // |x|, |y| a target may have (arena half size - robot radius)
};

enum class Move : std::uint8_t { stop, left, right, forward, backward };

// One robot's movement state (plain data; the controller keeps one per robot).
struct Navigator {
  double target_x = 0.0;
  double target_y = 0.0;
  Move move = Move::stop;
  int ticks_left = 0;
  bool has_pending = false;  // CPFA-ARGoS's movement stack holds at most one move
  Move pending = Move::stop;
  double pending_size = 0.0;  // degrees for turns, metres for drives
};

class Navigation {
 public:
  explicit Navigation(const NavigationSettings& settings) : settings_(settings) {}
  const NavigationSettings& settings() const { return settings_; }

  // A target beyond the target limit is refused: the robot keeps its own
  // position as the target and turns right 37.5 degrees (CPFA-ARGoS's rule).
  void set_target(Navigator& navigator, RobotIo& io, double x, double y) const;
  // Ends the current move (the wheels keep turning until the next step sets them).
  void stop(Navigator& navigator) const {
    navigator.move = Move::stop;
    navigator.ticks_left = 0;
  }
  // Closer to the target than the arrival tolerance.
  bool at_target(const Navigator& navigator, const RobotIo& io) const;
  // One tick: proximity check, then the current move (sets the wheels). Inline: a robot on its own
  // spends most of its ticks here, counting its move down.
  void step(Navigator& navigator, RobotIo& io) const {
    const ProximityVector reading = io.proximity();
    if (reading.x != 0.0 || reading.y != 0.0) avoid_collision(navigator, io, reading);
    if (navigator.move == Move::stop) {
      io.set_wheels(Wheels::stopped);
      plan_next_move(navigator, io);
      return;
    }
    // The wheels are not touched on the tick a move runs out: they keep their
    // speed one more tick, as CPFA-ARGoS's do.
    if (navigator.ticks_left-- <= 0) {
      stop(navigator);
      return;
    }
    io.set_wheels(wheels_for(navigator.move));
  }

 private:
  static Wheels wheels_for(Move move) {
    switch (move) {
      case Move::left: return Wheels::turn_left;
      case Move::right: return Wheels::turn_right;
      case Move::forward: return Wheels::forward;
      case Move::backward: return Wheels::backward;
      case Move::stop: break;
    }
    return Wheels::stopped;
  }
  // A reading other than zero: turns away when it points into the cone ahead.
  void avoid_collision(Navigator& navigator, RobotIo& io, ProximityVector reading) const;
  void plan_next_move(Navigator& navigator, RobotIo& io) const;
  void take_up(Navigator& navigator, Move move, double size) const;
  void turn_left(Navigator& navigator, double degrees) const;
  void turn_right(Navigator& navigator, double degrees) const;
  void drive(Navigator& navigator, double metres) const;
  int turn_ticks(double degrees) const;

  NavigationSettings settings_;
};

}  // namespace forage::sim
