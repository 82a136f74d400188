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

std::vector<std::array<double, 2>> ddsa_corners(int number, int robots, double gap, double limit) {
  std::vector<std::array<double, 2>> corners;
  double x = 0.0, y = 0.0;
  for (int circuit = 0;; ++circuit) {
    const auto legs = ddsa_leg_lengths(number, robots, circuit);
    for (int leg = 0; leg < 4; ++leg) {
      x += kDirectionX[leg] * static_cast<double>(legs[static_cast<std::size_t>(leg)]) * gap;
      y += kDirectionY[leg] * static_cast<double>(legs[static_cast<std::size_t>(leg)]) * gap;
      corners.push_back({std::clamp(x, -limit, limit), std::clamp(y, -limit, limit)});
      if (std::abs(x) > limit || std::abs(y) > limit) return corners;
    }
  }
}

DdsaController::DdsaController(int robots, double gap)
    : robots_count_(robots), gap_(gap), robots_(static_cast<std::size_t>(robots)) {}

void DdsaController::next_corner(Robot& robot, int number, double limit) {
  // Corners are computed incrementally so a step never allocates.
  const auto legs = ddsa_leg_lengths(number, robots_count_, robot.circuit);
  const double length = static_cast<double>(legs[static_cast<std::size_t>(robot.leg)]) * gap_;
  const double unclamped_x = robot.corner_x + kDirectionX[robot.leg] * length;
  const double unclamped_y = robot.corner_y + kDirectionY[robot.leg] * length;
  if (std::abs(robot.corner_x) > limit || std::abs(robot.corner_y) > limit) {
    robot.state = State::done;  // the previous corner already lay beyond the walls
    return;
  }
  robot.corner_x = unclamped_x;
  robot.corner_y = unclamped_y;
  if (++robot.leg == 4) {
    robot.leg = 0;
    ++robot.circuit;
  }
}

void DdsaController::sweep(Robot& robot, RobotIo& io) {
  robot.state = State::sweeping;
  io.set_searching(true);
  const double limit = io.arena_half_size();
  io.travel_to(std::clamp(robot.corner_x, -limit, limit), std::clamp(robot.corner_y, -limit, limit), 0.0);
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
