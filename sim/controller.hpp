#pragma once
// What a controller sees and drives: its own robot's sensors and actuators,
// nothing of the world's global state (the ARGoS split). The world owns the
// experiment logic (placing resources, counting deliveries); a controller only
// asks its robot to pick up, deliver, move and talk to the nest.
#include <cstdint>

#include "core/random.hpp"
#include "sim/pheromone_board.hpp"

namespace forage::sim {

enum class DecisionPoint : std::uint8_t { pickup, nest };
enum class StrategyChoice : std::uint8_t { uniform, clustered };

// One robot's sensors and actuators, handed to its controller for one call.
class RobotIo {
 public:
  virtual ~RobotIo() = default;

  // Sensors. Position and heading are odometry in the nest frame (metres, radians).
  virtual double x() const = 0;
  virtual double y() const = 0;
  virtual double heading() const = 0;
  virtual double time() const = 0;            // simulated seconds
  virtual bool motion_done() const = 0;       // the last motion command has finished
  virtual bool resource_in_reach() const = 0; // only sensed while searching
  virtual bool timer_fired() const = 0;
  virtual bool carrying() const = 0;
  virtual bool at_nest() const = 0;
  virtual double arena_half_size() const = 0; // the robot knows its arena (metres)
  virtual Random& random() = 0;               // the robot's own random source

  // The nest's pheromone list; a controller reads it only while at the nest.
  virtual const PheromoneBoard& nest_pheromones() const = 0;

  // Motion actuators: turn in place, then drive straight (SPEC section 2).
  virtual void travel_to(double x, double y, double arrival_radius) = 0;
  virtual void travel_to_nest() = 0;  // ends once the robot's centre is inside the nest disc
  virtual void search_step(double heading) = 0;  // one search step; ends early after an avoidance manoeuvre
  virtual void turn_in_place(double angle) = 0;
  virtual void stop() = 0;
  virtual void set_searching(bool searching) = 0;  // enables the resource sensor and pickups
  virtual void set_timer(double seconds) = 0;

  // Gripper and survey: picks up the resource in reach and returns n, the other
  // resources within the survey radius (-1 when none was in reach). The survey
  // costs one full in-place turn, which the controller makes.
  virtual int pick_up() = 0;
  virtual bool deliver() = 0;  // at the nest with a resource
  virtual void lay_pheromone(double x, double y, double decay_rate) = 0;  // at the nest

  // Reporting, for the experiment's record.
  virtual void record_site_fidelity_return() = 0;
  virtual void record_decision(DecisionPoint point, double stimulus, StrategyChoice choice) = 0;
};

// A swarm controller keeps one state per robot (by index) and is called for a
// robot only when something happened to it: its motion finished, a resource
// came in reach while searching, or its timer fired (and once at the start).
class Controller {
 public:
  virtual ~Controller() = default;
  virtual void handle(int robot, RobotIo& io) = 0;
};

}  // namespace forage::sim
