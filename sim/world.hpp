#pragma once
// The simulated world and its single entry point, World::step().
//
// One tick runs the phases of an ARGoS step, in ARGoS's order
// (docs/model.md, "The tick"):
//   1. clock       the tick count grows by one (the first step is tick 1)
//   2. physics     every robot's wheel command from the last control step is
//                  applied at once: bodies that meet push and slide as
//                  dynamics2d's do (sim/body_contacts.hpp); the arena's edge
//                  stops them
//   3. loop        experiment logic: pheromone decay every decision period,
//                  jumble re-placement
//   4. control     each robot, in index order, senses and runs its
//                  controller, which may pick up, deliver, lay pheromones and
//                  set the wheels for the next tick
// Robots are processed in index order, so a run is a pure function of
// (scenario, strategy, distribution, seed). After construction a step does
// not allocate (jumble's re-placement every 20 minutes reuses reserved memory
// but may allocate pile scratch space).
#include <array>
#include <cstdint>
#include <variant>
#include <vector>

#include "core/random.hpp"
#include "sim/body_contacts.hpp"
#include "sim/controller.hpp"
#include "sim/cpfa_controller.hpp"
#include "sim/ddsa_controller.hpp"
#include "sim/pheromone_board.hpp"
#include "sim/placement.hpp"
#include "sim/resource_field.hpp"
#include "sim/robot_index.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"
#include "sim/trial.hpp"

namespace forage::sim {

struct Decision {
  std::int64_t tick;
  int robot;
  DecisionPoint point;
  double stimulus;
  StrategyChoice choice;
};

// Wall time spent in each phase (filled only when profiling is on). Robot
// work (its physics and its controller step) is also timed robot by robot and
// split by whether the robot was provably alone at that moment (no other
// robot within sensing reach: its ring reads zero without a look) or not;
// the cost of reading the clock is measured once and taken off each sample.
struct StepProfile {
  double physics = 0, loop = 0, control = 0;  // seconds
  std::int64_t robot_ticks = 0;       // robots x ticks
  std::int64_t lone_robot_ticks = 0;  // of which the robot was alone at its controller step
  double lone_seconds = 0;            // physics and controller work of alone robots
  double crowd_seconds = 0;           // the same for the others
};

// The scenario a strategy actually runs in: DDSA brings its own clock rate
// (DDSA-ARGoS's experiments run at 32 ticks per second).
Scenario effective_scenario(const Scenario& scenario, const Strategy& strategy);

// sim::check_motion for a strategy that brings its own clock and tolerances
// (DDSA); CPFA and ADMA move by the scenario's, checked when it was read.
// InputError naming `source` (the strategy file).
void check_motion(const Scenario& scenario, const Strategy& strategy, const std::string& source);

class World {
 public:
  World(const Scenario& scenario, const Strategy& strategy, Distribution distribution, std::uint64_t seed);
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  void step();
  void run_until(std::int64_t tick);  // stops early once finished()
  void run_to_end() { run_until(scenario_.total_ticks()); }
  // Every tick simulated, or every resource picked up (ARGoS's end condition).
  bool finished() const;

  RunResult result() const;

  // Read-only views for tests, rendering, replays and benchmarks.
  const Scenario& scenario() const { return scenario_; }
  std::int64_t tick() const { return tick_; }
  double time() const { return static_cast<double>(tick_) / scenario_.ticks_per_second; }
  int robot_count() const { return scenario_.robots; }
  double robot_x(int robot) const { return x_[static_cast<std::size_t>(robot)]; }
  double robot_y(int robot) const { return y_[static_cast<std::size_t>(robot)]; }
  double robot_heading(int robot) const { return heading_[static_cast<std::size_t>(robot)]; }
  bool robot_carrying(int robot) const { return carrying_[static_cast<std::size_t>(robot)] != 0; }
  Activity robot_activity(int robot) const { return activity_[static_cast<std::size_t>(robot)]; }
  bool robot_searching(int robot) const { return robot_activity(robot) == Activity::searching; }
  // ADMA: the strategy a robot runs now (CPFA: always uniform; DDSA: uniform).
  StrategyChoice robot_strategy(int robot) const;
  const ResourceField& resources() const { return resources_; }
  const PheromoneBoard& pheromones() const { return pheromones_; }
  BasicDistribution current_distribution() const { return current_distribution_; }
  int redistributions() const { return redistributions_; }
  int resources_delivered() const { return delivered_; }

  // Skipping neighbour look-ups while nothing can be near is exact; tests turn
  // it off to prove that results do not change. Off, the fast engine runs as
  // the reference does (its savings build on these shortcuts).
  void set_proximity_shortcuts(bool on) { proximity_shortcuts_ = on; }
  // The fast engine (the default) or the reference it is tested against; may
  // be switched between any two steps.
  void set_engine(Engine engine) { engine_ = engine; }
  Engine engine() const { return engine_; }

  // Options off by default (they cost time or memory).
  void enable_profiling(bool on);
  const StepProfile& profile() const { return profile_; }
  void record_decisions(bool on) { record_decisions_ = on; }
  const std::vector<Decision>& decisions() const { return decisions_; }
  // Keeps each robot's position once per simulated second for `seconds`.
  void record_trails(int seconds);
  // Robot's trail, oldest first.
  std::vector<std::array<double, 2>> trail(int robot) const;

 private:
  friend class RobotIo;

  void place_start_grid();
  void place_initial_resources(Distribution distribution);
  void apply_physics();
  void plan_motion(int robot);  // this tick's command as a velocity and a turn; moves a lone robot
  void move_crowd();            // the robots that may touch: contacts solved, then moved
  void move_freely(int robot);  // a crowd robot touching no one: as commanded
  void move_freely(int robot, double distance, double angle, double velocity_x, double velocity_y);
  void find_contacts();
  void solve_crowd_in_sub_steps();
  void find_crowd_neighbours();
  template <typename Visit>
  void visit_contact_candidates(int robot, Visit&& visit);
  bool all_pairs() const { return all_pairs_ && fast(); }
  template <typename Visit>
  void visit_robots_within(int robot, double reach, Visit&& visit);
  double clock_cost_ = 0.0;    // seconds one clock reading pair costs (profiling)
  void run_loop_functions();
  void run_controllers();

  double drive_per_tick(Wheels wheels) const;
  double turn_per_tick(Wheels wheels) const;
  void tabulate_motion(const ContactSettings& body);
  bool drive(int robot, double distance);  // a lone robot's drive (false: the arena's edge stopped it)
  void place(int robot, double x, double y, double distance);
  void rotate(int robot, double angle);
  void refresh_direction(std::size_t robot);
  bool fast() const { return engine_ == Engine::fast && proximity_shortcuts_; }
  ProximityVector sense_proximity(int robot);
  ProximityVector sense_proximity_reference(int robot);
  bool cast_ray(int k, double x, double y, double ux0, double uy0, double ox, double oy, double disc,
                std::array<double, 24>& hit) const;
  std::uint32_t cast_window(double x, double y, double ux0, double uy0, double ox, double oy, double disc,
                            std::array<double, 24>& hit) const;
  void locate_gripper(int robot);
  ProximityVector reading_of(const std::array<double, 24>& hit, std::uint32_t seen) const;
  ProximityVector sense_proximity_fast(int robot);
  std::uint32_t cast_ring_at_neighbours(int robot, const int* neighbours, int count,
                                        std::array<double, 24>& hit);
  void remember_robot_clearance(int robot, double closest_squared);
  int find_resource_in_reach(int robot);
  void record_trail_sample();

  Scenario scenario_;
  std::variant<CpfaController, DdsaController> controller_;
  Random placement_random_;
  std::vector<Random> robot_random_;

  // Robots: flat arrays by index.
  std::vector<double> x_, y_, heading_;
  std::vector<double> direction_x_, direction_y_;  // unit vector of the heading, when not stale
  std::vector<std::uint8_t> direction_stale_;
  std::vector<Wheels> wheels_, previous_wheels_;  // the command for this tick's physics, and the last tick's
  std::vector<Activity> activity_;
  std::vector<std::uint8_t> carrying_;
  // The last tick through which no other robot can be within sensing reach
  // (so the proximity ring reads zero and a drive cannot touch anyone), and
  // through which no resource can be within pickup range: exact bounds from
  // the last look, since bodies move at most one drive step a tick.
  std::vector<std::int64_t> robot_clear_until_, resource_clear_until_;
  // Bodies (sim/body_contacts.hpp): the velocity each had at the end of the
  // last tick, and this tick's planned velocity, commanded velocity, turning
  // rate and turn (radians) by robot.
  std::vector<double> body_velocity_x_, body_velocity_y_;
  std::vector<double> velocity_x_, velocity_y_, target_x_, target_y_, spin_, turn_;
  std::vector<double> gripper_x_, gripper_y_;  // a robot's gripper centre, where a look last needed it
  std::vector<double> next_x_, next_y_;  // a crowd robot's position at the end of the tick, before it is placed
  std::vector<double> distance_;  // this tick's commanded drive (metres), by robot
  std::vector<std::uint8_t> in_contact_;
  std::vector<int> crowd_;  // this tick's robots not provably alone, in index order
  std::vector<BodyContact> contacts_;
  std::vector<int> partners_;  // find_contacts' room for one robot's candidates
  ContactSolver contact_solver_;  // configured for a sub-step (contact_sub_steps a tick)
  // The fast engine keeps at most this many neighbours a look (more: the reference's look).
  static constexpr int kNeighbourCapacity = 16;
  // The robots within sensing reach at a robot's last look (robot-major, kNeighbourCapacity slots a
  // robot) and the tick of that look (-1: none, or the list overflowed). Bodies move only in the physics
  // phase, so a look at tick t sees the positions the physics of tick t + 1 starts from, and the
  // sensing reach exceeds the contact reach: every body it can touch is in the list.
  std::vector<int> neighbours_, neighbour_count_;
  std::vector<std::int64_t> neighbours_tick_;
  // The tick whose neighbour lists find_crowd_neighbours made for every robot after the physics (counts
  // past the capacity included), -1: none.
  std::int64_t neighbours_found_tick_ = -1;

  RobotArrays robot_arrays_;  // the view of the arrays above that RobotIo reads and writes

  ResourceField resources_;
  PheromoneBoard pheromones_;
  RobotIndex robot_index_;         // cells just wider than the sensing reach, with their cell list
  bool scan_cells_ = false;        // this tick's looks scan robot_index_'s cell list (most robots look)
  RobotIndex coarse_robot_index_;  // cells three times as wide, to prove a robot is alone
  // A small swarm's fast engine reads every robot's position instead of the indexes (a pass over a few
  // dozen positions), and then does not keep them current: a look's neighbours are the robots within
  // reach, and a robot is proved alone from its nearest robot of all. The indexes are brought up to date
  // at the first step of another engine. 48 robots at the default density measured 0.93 of the indexes'
  // engine (64 robots 0.96; 48 in an 8 m arena, a crowd all along, 1.02), so the fidelity table's 48 pay.
  static constexpr int kAllPairsRobots = 48;
  bool all_pairs_ = false;       // robots <= kAllPairsRobots
  bool indexes_current_ = true;  // both indexes hold every robot's position

  BasicDistribution current_distribution_ = BasicDistribution::uniform;
  BasicDistribution initial_distribution_ = BasicDistribution::uniform;
  int redistributions_ = 0;
  std::int64_t tick_ = 0;
  std::int64_t next_redistribution_tick_ = -1;

  // Derived per-tick constants.
  double step_per_tick_ = 0.0;      // metres driven in one tick
  double turn_per_tick_ = 0.0;      // radians turned in one tick
  struct TickMotion {
    double distance, angle;  // metres driven and radians turned in a tick
  };
  static constexpr std::size_t kWheelCommands = 5;  // the values of Wheels
  std::array<std::array<TickMotion, kWheelCommands>, kWheelCommands> motion_by_commands_{};  // [before][now]
  double body_limit_ = 0.0;         // |x|, |y| a robot's centre may reach
  std::array<std::array<double, 2>, 24> sensor_directions_{};  // the proximity ring, robot frame
  double sensing_reach_ = 0.0;      // centre distance below which the ring can see another robot
  double contact_reach_ = 0.0;      // centre distance below which two bodies can meet within a tick
  bool looks_cover_contacts_ = false;  // a look's neighbours hold every body a robot can touch next tick
  int decision_ticks_ = 1;          // ticks per decision period
  double resource_far_distance_ = 0.0;  // lower bound on the distance of resources outside the 3 x 3 cells

  // Result.
  int delivered_ = 0;
  int collisions_ = 0;
  int pheromones_laid_ = 0;
  int site_fidelity_returns_ = 0;
  std::vector<double> driven_;  // metres, by robot
  int uniform_choices_ = 0;
  int clustered_choices_ = 0;
  int initially_isolated_ = 0;
  int initial_resources_ = 0;
  std::uint64_t delivery_hash_ = 0xcbf29ce484222325ULL;

  bool proximity_shortcuts_ = true;
  Engine engine_ = Engine::fast;
  bool profiling_ = false;
  StepProfile profile_;
  bool record_decisions_ = false;
  std::vector<Decision> decisions_;
  int trail_seconds_ = 0;
  std::vector<std::array<double, 2>> trails_;  // robot-major ring buffers
};

}  // namespace forage::sim
