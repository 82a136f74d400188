#include "sim/ddsa_controller.hpp"

#include <algorithm>
#include <cmath>

namespace forage::sim {

namespace {
constexpr double kDirectionX[4] = {1, 0, -1, 0};  // north, east, south, west as DDSA-ARGoS lays them
constexpr double kDirectionY[4] = {0, -1, 0, 1};
}  // namespace

std::array<std::int64_t, 4> ddsa_leg_lengths(int number, int robots, int circuit) {
  const std::int64_t i = number;
  const std::int64_t n = robots;
  if (circuit == 0) return {i, i, 2 * i, 2 * i};
  const std::int64_t north = 2 * i + (2 * static_cast<std::int64_t>(circuit) - 1) * n;
  return {north, north, north + n, north + n};
}

std::array<double, 2> ddsa_leg_direction(int leg) {
  return {kDirectionX[leg], kDirectionY[leg]};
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

DdsaController::DdsaController(int robots, const DdsaControllerSettings& settings)
    : robots_count_(robots),
      settings_(settings),
      navigation_(settings.navigation),
      robots_(static_cast<std::size_t>(robots)) {}

bool DdsaController::spiral_complete(int robot) const {
  return robots_[static_cast<std::size_t>(robot)].spiral.circuit >= settings_.circuits;
}

// Steps are produced one at a time so a tick never allocates.
bool DdsaController::next_step(SpiralStep& spiral, int number) const {
  if (spiral.circuit >= settings_.circuits) return false;
  if (spiral.steps_left < 0) spiral.steps_left = ddsa_leg_lengths(number, robots_count_, 0)[0];
  while (spiral.steps_left == 0) {
    if (++spiral.leg == 4) {
      spiral.leg = 0;
      if (++spiral.circuit >= settings_.circuits) return false;
    }
    spiral.steps_left = ddsa_leg_lengths(number, robots_count_, spiral.circuit)[static_cast<std::size_t>(spiral.leg)];
  }
  --spiral.steps_left;
  return true;
}

void DdsaController::step(int index, RobotIo& io) {
  Robot& robot = robots_[static_cast<std::size_t>(index)];
  switch (robot.state) {
    case State::searching:
      search(robot, index + 1, io);
      if (robot.state != State::searching) return;  // DDSA-ARGoS skips moving on the tick of a find
      break;
    case State::returning:
      io.show(Activity::returning);
      if (io.at_nest()) {
        if (io.carrying()) io.deliver();
        robot.state = State::resuming;
        navigation_.set_target(robot.navigator, io, robot.return_x, robot.return_y);
      } else {
        navigation_.set_target(robot.navigator, io, 0.0, 0.0);
      }
      break;
    case State::resuming:
      io.show(Activity::departing);
      if (navigation_.at_target(robot.navigator, io)) {
        robot.state = State::searching;
        navigation_.set_target(robot.navigator, io, robot.resume_x, robot.resume_y);
      }
      break;
  }
  navigation_.step(robot.navigator, io);
}

void DdsaController::search(Robot& robot, int number, RobotIo& io) {
  io.show(Activity::searching);
  if (!io.carrying()) io.pick_up();
  if (io.carrying()) {
    robot.return_x = io.x();
    robot.return_y = io.y();
    robot.resume_x = robot.navigator.target_x;
    robot.resume_y = robot.navigator.target_y;
    robot.state = State::returning;
    return;
  }
  if (robot.spiral.circuit >= settings_.circuits) {
    navigation_.stop(robot.navigator);
    return;
  }
  // DDSA-ARGoS compares the squared distance with the arrival tolerance here:
  // the next spiral point is set within sqrt(0.01) = 0.1 m of the current one.
  const double dx = io.x() - robot.navigator.target_x;
  const double dy = io.y() - robot.navigator.target_y;
  if (dx * dx + dy * dy >= settings_.navigation.arrival_tolerance) return;
  if (!next_step(robot.spiral, number)) {
    navigation_.stop(robot.navigator);
    return;
  }
  const double gap = settings_.searcher_gap;
  navigation_.set_target(robot.navigator, io, robot.navigator.target_x + kDirectionX[robot.spiral.leg] * gap,
                         robot.navigator.target_y + kDirectionY[robot.spiral.leg] * gap);
}

}  // namespace forage::sim
