#pragma once
// What a controller sees and drives: its own robot's sensors and actuators,
// nothing of the world's global state (the ARGoS split). The world owns the
// experiment logic (placing resources, counting deliveries); a controller only
// asks its robot to pick up, deliver, drive its wheels and talk to the nest.
//
// As in ARGoS, every controller is stepped once per tick for each of its
// robots, after the physics moved them (docs/model.md, "The tick").
#include <cstddef>
#include <cstdint>

#include "core/random.hpp"
#include "sim/pheromone_board.hpp"

namespace forage::sim {

class World;

enum class DecisionPoint : std::uint8_t { pickup, nest };
enum class StrategyChoice : std::uint8_t { uniform, clustered };

// The differential-drive command the physics applies on the next tick.
enum class Wheels : std::uint8_t { stopped, forward, backward, turn_left, turn_right };

// What the robot is doing, for pictures and replays only (an LED, in ARGoS terms).
enum class Activity : std::uint8_t { departing, searching, surveying, returning, idle };

// The proximity ring's summed reading in the robot's frame: the mean over the
// 24 sensors of (reading x unit vector of the sensor's angle); zero when no
// sensor sees anything.
struct ProximityVector {
  double x = 0.0;  // metres-free: readings are exp(-distance) in (0.9, 1]
  double y = 0.0;
};

// The world's arrays (indexed by robot) that a robot's most used sensors and
// actuators read and write: the world fills one view when it is made, so that
// RobotIo's accessors are plain loads and stores inlined into the controllers.
struct RobotArrays {
  const double* x = nullptr;
  const double* y = nullptr;
  const double* heading = nullptr;
  const std::uint8_t* carrying = nullptr;
  Wheels* wheels = nullptr;
  Activity* activity = nullptr;
  // Through which tick a robot's proximity ring reads zero without a look
  // (the world's proof that no other robot is within sensing reach); only
  // while `proximity_shortcuts` is on.
  const std::int64_t* reads_zero_until = nullptr;
  const bool* proximity_shortcuts = nullptr;
  const std::int64_t* tick = nullptr;
  int ticks_per_second = 1;
  double nest_radius_squared = 0.0;
};

// One robot's sensors and actuators, handed to its controller for one step.
class RobotIo {
 public:
  RobotIo(World& world, const RobotArrays& arrays, int robot)
      : world_(world), arrays_(arrays), robot_(static_cast<std::size_t>(robot)) {}

  // Sensors. Position and heading come from the positioning sensor (metres, radians).
  double x() const { return arrays_.x[robot_]; }
  double y() const { return arrays_.y[robot_]; }
  double heading() const { return arrays_.heading[robot_]; }
  std::int64_t tick() const { return *arrays_.tick; }  // 1 on the first step, as ARGoS's simulation clock
  int ticks_per_second() const { return arrays_.ticks_per_second; }
  ProximityVector proximity() {
    if (*arrays_.proximity_shortcuts && tick() <= arrays_.reads_zero_until[robot_]) return {};
    return look();
  }
  bool carrying() const { return arrays_.carrying[robot_] != 0; }
  bool at_nest() const { return x() * x() + y() * y() < arrays_.nest_radius_squared; }  // centre inside the nest disc
  double arena_half_size() const;
  Random& random();           // the robot's own random source

  // The nest's pheromone list; a controller reads it only while at the nest.
  const PheromoneBoard& nest_pheromones() const;

  // Actuators.
  void set_wheels(Wheels wheels) { arrays_.wheels[robot_] = wheels; }
  void show(Activity activity) { arrays_.activity[robot_] = activity; }
  // Gripper and survey: picks up a resource within pickup range and returns n,
  // the other resources within the survey radius (-1 when none was in reach).
  int pick_up();
  // The resource sensor: resources within `radius` metres of the robot.
  int resources_near(double radius) const;
  bool deliver();  // at the nest with a resource
  void lay_pheromone(double x, double y, double laid_time, double decay_rate);  // at the nest

  // Reporting, for the experiment's record.
  void record_collision();
  void record_site_fidelity_return();
  void record_decision(DecisionPoint point, double stimulus, StrategyChoice choice);

 private:
  ProximityVector look();  // the ring's reading, when the world has not proved it zero
  int index() const { return static_cast<int>(robot_); }

  World& world_;
  const RobotArrays& arrays_;
  std::size_t robot_;
};

}  // namespace forage::sim
