#include "sim/ddsa_controller.hpp"

#include <algorithm>
#include <cmath>

namespace forage::sim {

namespace {
constexpr double kDirectionX[4] = {0, 1, 0, -1};  // north, east, south, west
constexpr double kDirectionY[4] = {1, 0, -1, 0};
}  // namespace

std::array<std::int64_t, 4> ddsa_leg_lengths(int number, int robots, int circuit) {
  const std::int64_t i = number;
  const std::int64_t n = robots;
  if (circuit == 0) return {i, i, 2 * i, 2 * i};
  const std::int64_t north = 2 * i + (2 * static_cast<std::int64_t>(circuit) - 1) * n;
  return {north, north, north + n, north + n};
}

void advance_spiral(SpiralCursor& cursor, int number, int robots, double gap) {
  const auto legs = ddsa_leg_lengths(number, robots, cursor.circuit);
  const double length = static_cast<double>(legs[static_cast<std::size_t>(cursor.leg)]) * gap;
  cursor.x += kDirectionX[cursor.leg] * length;
  cursor.y += kDirectionY[cursor.leg] * length;
  if (++cursor.leg == 4) {
    cursor.leg = 0;
    ++cursor.circuit;
  }
}

std::vector<std::array<double, 2>> ddsa_corners(int number, int robots, double gap, double limit) {
  std::vector<std::array<double, 2>> corners;
  SpiralCursor cursor;
  do {
    advance_spiral(cursor, number, robots, gap);
    corners.push_back({std::clamp(cursor.x, -limit, limit), std::clamp(cursor.y, -limit, limit)});
  } while (std::abs(cursor.x) <= limit && std::abs(cursor.y) <= limit);
  return corners;
}

DdsaController::DdsaController(int robots, double gap)
    : robots_count_(robots), gap_(gap), robots_(static_cast<std::size_t>(robots)) {}

void DdsaController::next_corner(Robot& robot, int number, double limit) {
  // Corners are computed one at a time so a step never allocates.
  if (std::abs(robot.spiral.x) > limit || std::abs(robot.spiral.y) > limit) {
    robot.state = State::done;  // the previous corner already lay beyond the walls
    return;
  }
  advance_spiral(robot.spiral, number, robots_count_, gap_);
}

void DdsaController::sweep(Robot& robot, RobotIo& io) {
  robot.state = State::sweeping;
  io.set_searching(true);
  const double limit = io.arena_half_size();
  io.travel_to(std::clamp(robot.spiral.x, -limit, limit), std::clamp(robot.spiral.y, -limit, limit), 0.0);
}

void DdsaController::handle(int index, RobotIo& io) {
  Robot& robot = robots_[static_cast<std::size_t>(index)];
  const int number = index + 1;
  const double limit = io.arena_half_size();
  switch (robot.state) {
    case State::start:
      next_corner(robot, number, limit);
      sweep(robot, io);
      break;
    case State::sweeping:
      if (io.resource_in_reach()) {
        if (io.pick_up() < 0) break;
        robot.resume_x = io.x();
        robot.resume_y = io.y();
        robot.state = State::returning;
        io.set_searching(false);
        io.travel_to_nest();
      } else if (io.motion_done()) {
        next_corner(robot, number, limit);
        if (robot.state == State::done) {
          io.set_searching(false);
          io.stop();
        } else {
          sweep(robot, io);
        }
      }
      break;
    case State::returning:
      if (io.motion_done()) {
        io.deliver();
        robot.state = State::resuming;
        io.travel_to(robot.resume_x, robot.resume_y, 0.0);
      }
      break;
    case State::resuming:
      if (io.motion_done()) sweep(robot, io);
      break;
    case State::done:
      break;
  }
}

}  // namespace forage::sim
