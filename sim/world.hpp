#pragma once
// The simulated world and its single entry point, World::step().
//
// One tick runs these phases in order (Box2D style, each timed when profiling):
//   1. sense             detect resources in reach
//   2. decide            controllers handle their robots' events (pickups,
//                        deliveries and pheromones happen here, robot by robot)
//   3. move              turn-then-drive with obstacle avoidance; robots never
//                        overlap and never leave the arena
//   4. decay pheromones  remove the ones below the weight threshold
//   5. loop functions    experiment logic: jumble re-placement
// Robots are processed in index order, so a run is a pure function of
// (scenario, strategy, distribution, seed). After construction a step does
// not allocate (jumble's re-placement every 20 minutes reuses reserved memory
// but may allocate pile scratch space).
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/random.hpp"
#include "sim/controller.hpp"
#include "sim/pheromone_board.hpp"
#include "sim/placement.hpp"
#include "sim/resource_field.hpp"
#include "sim/robot_index.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"
#include "sim/trial.hpp"

namespace forage::sim {

enum class MotionKind : std::uint8_t { idle, turn, travel, search_step };
// avoid_*: rotate away from an obstacle until the way is free, step forward.
// retreat_* and waiting: a robot blocked for stuck_time backs away from its
// nearest neighbour and waits a random moment, so a crowd at the nest always
// dissolves (the spec's rotate-until-free alone can gridlock a dense ring).
enum class MotionPhase : std::uint8_t {
  done, turning, driving, avoid_turning, avoid_driving, retreat_turning, retreat_driving, waiting
};

// Per-robot motion state (hot: touched every tick).
struct Motion {
  MotionKind kind = MotionKind::idle;
  MotionPhase phase = MotionPhase::done;
  int turn_ticks_left = 0;
  double target_heading = 0.0;
  double goal_x = 0.0;
  double goal_y = 0.0;
  double arrival_radius = 0.0;
  double drive_left = 0.0;  // metres
  double avoid_turn_sign = 1.0;
  int blocked_ticks = 0;  // ticks blocked since the robot last drove freely
  int wait_ticks = 0;
};

// What the proximity sensors report in the robot's direction of travel.
struct ObstacleReading {
  bool blocked = false;
  double turn_sign = 1.0;      // +1: turn left (counter-clockwise) to get away
  bool neighbour_seen = false;
  double neighbour_dx = 0.0;   // nearest robot in range, relative position (metres)
  double neighbour_dy = 0.0;
  int blocker = -1;            // the nearest robot in the corridor, if any
};

struct Decision {
  std::int64_t tick;
  int robot;
  DecisionPoint point;
  double stimulus;
  StrategyChoice choice;
};

// Wall time spent in each phase (filled only when profiling is on).
struct StepProfile {
  double sense = 0, decide = 0, move = 0, decay = 0, loop = 0;  // seconds
};

class World {
 public:
  World(const Scenario& scenario, const Strategy& strategy, Distribution distribution, std::uint64_t seed);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  void step();
  void run_until(std::int64_t tick);  // stops early once finished()
  void run_to_end() { run_until(scenario_.total_ticks()); }
  // Every tick simulated, or nothing left to find and carry.
  bool finished() const;

  RunResult result() const;

  // Read-only views for tests, rendering and benchmarks.
  const Scenario& scenario() const { return scenario_; }
  std::int64_t tick() const { return tick_; }
  double time() const { return static_cast<double>(tick_) / scenario_.ticks_per_second; }
  int robot_count() const { return scenario_.robots; }
  double robot_x(int robot) const { return x_[static_cast<std::size_t>(robot)]; }
  double robot_y(int robot) const { return y_[static_cast<std::size_t>(robot)]; }
  double robot_heading(int robot) const { return heading_[static_cast<std::size_t>(robot)]; }
  bool robot_carrying(int robot) const { return carrying_[static_cast<std::size_t>(robot)] != 0; }
  bool robot_searching(int robot) const { return searching_[static_cast<std::size_t>(robot)] != 0; }
  const ResourceField& resources() const { return resources_; }
  const PheromoneBoard& pheromones() const { return pheromones_; }
  BasicDistribution current_distribution() const { return current_distribution_; }
  int redistributions() const { return redistributions_; }
  int resources_delivered() const { return delivered_; }

  // Skipping neighbour look-ups while nothing can be near is exact; tests turn
  // it off to prove that results do not change.
  void set_proximity_shortcuts(bool on) { proximity_shortcuts_ = on; }

  // Options off by default (they cost time or memory).
  void enable_profiling(bool on) { profiling_ = on; }
  const StepProfile& profile() const { return profile_; }
  void record_decisions(bool on) { record_decisions_ = on; }
  const std::vector<Decision>& decisions() const { return decisions_; }
  // Keeps each robot's position once per simulated second for `seconds`.
  void record_trails(int seconds);
  // Robot's trail, oldest first.
  std::vector<std::array<double, 2>> trail(int robot) const;

 private:
  class Io;
  friend class Io;

  void place_start_grid();
  void place_initial_resources(Distribution distribution);
  void sense();
  void decide();
  void move();
  void decay_pheromones();
  void run_loop_functions();

  void record_trail_sample();
  void request_reach_check(std::size_t robot);
  void raise_event(std::size_t robot);
  void signal_motion_done(std::size_t robot);
  void collect_due_timers();
  void advance_motion(int robot);
  void plan_travel(int robot);
  void turn_then_drive(int robot, double heading);
  ObstacleReading sense_obstacles(int robot);
  bool still_blocked(int robot) const;
  void start_retreat(int robot, const ObstacleReading& reading);
  void finish_manoeuvre(int robot);
  void remember_robot_clearance(int robot, double closest_squared);
  bool clear_of_robots(int robot, double x, double y) const;
  bool drive(int robot, double distance, bool corridor_clear);
  void rotate_one_tick(int robot, double sign);
  void move_forward(int robot, double distance);  // unchecked: the caller proved the way free
  void place(int robot, double x, double y, double distance);  // a step of `distance` to (x, y)
  void set_heading(int robot, double heading);

  Scenario scenario_;
  std::unique_ptr<Controller> controller_;
  Random placement_random_;
  std::vector<Random> robot_random_;

  // Robots: flat arrays by index (hot state first).
  std::vector<double> x_, y_, heading_, direction_x_, direction_y_;
  std::vector<Motion> motion_;
  std::vector<std::uint8_t> carrying_, searching_, check_reach_, motion_event_, reach_event_;
  std::vector<std::int64_t> timer_tick_;
  std::int64_t earliest_timer_tick_ = INT64_MAX;
  // Robots whose controller must be called this tick, and those whose
  // resource sensor must look (they moved while searching).
  std::vector<std::uint8_t> event_pending_;
  std::vector<std::size_t> pending_events_, handling_, reach_checks_;
  // Ticks during which no other robot can come within sensing range, and no
  // resource within pickup range (exact lower bounds from the last look).
  std::vector<std::uint16_t> robot_clear_ticks_, resource_clear_ticks_, wall_clear_ticks_;
  std::vector<int> last_blocker_;  // the robot that blocked the last look, or -1
  double resource_far_distance_ = 0.0;  // lower bound on the distance of resources outside the 3 x 3 cells

  ResourceField resources_;
  PheromoneBoard pheromones_;
  RobotIndex robot_index_;         // cells just wider than the interaction distance
  RobotIndex coarse_robot_index_;  // cells three times as wide, to prove a robot is alone

  BasicDistribution current_distribution_ = BasicDistribution::uniform;
  BasicDistribution initial_distribution_ = BasicDistribution::uniform;
  int redistributions_ = 0;
  std::int64_t tick_ = 0;
  std::int64_t next_redistribution_tick_ = -1;

  // Derived per-tick constants.
  double step_per_tick_ = 0.0;
  double turn_per_tick_ = 0.0;
  double turn_cosine_ = 1.0, turn_sine_ = 0.0;
  double reachable_limit_ = 0.0;  // |x|, |y| a travel goal may have
  int stuck_ticks_ = 1;
  double interaction_reach_ = 0.0;  // farthest a robot can be and still be sensed (corridor corner)

  // Result.
  int delivered_ = 0;
  int collisions_ = 0;
  int pheromones_laid_ = 0;
  int site_fidelity_returns_ = 0;
  double distance_driven_ = 0.0;
  int uniform_choices_ = 0;
  int clustered_choices_ = 0;
  int initially_isolated_ = 0;
  int initial_resources_ = 0;
  std::uint64_t delivery_hash_ = 0xcbf29ce484222325ULL;

  bool proximity_shortcuts_ = true;
  bool profiling_ = false;
  StepProfile profile_;
  bool record_decisions_ = false;
  std::vector<Decision> decisions_;
  int trail_seconds_ = 0;
  std::vector<std::array<double, 2>> trails_;  // robot-major ring buffers
};

}  // namespace forage::sim
