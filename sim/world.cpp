#include "sim/world.hpp"

#include "sim/proximity_ring.hpp"
#include "sim/proximity_sensor.hpp"
#include "sim/robots_within.hpp"
#include "sim/signed_zero.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

namespace forage::sim {

namespace {

constexpr double kPi = std::numbers::pi;
// The foot-bot's proximity ring (ARGoS): 24 sensors on the body's rim, the
// first at 7.5 degrees, each a ray of obstacle_range metres pointing outwards.
constexpr int kProximitySensors = 24;
constexpr double kFirstSensorAngle = kPi / 24;
constexpr double kSensorSpacing = kPi / 12;

// ARGoS's dynamics2d engine splits a tick into 10 sub-steps and takes up a new
// turning rate after the first: a turn moves the robot one tenth by the
// previous command and nine tenths by the new one (seen in ARGoS's own runs:
// a turn from rest covers 0.9 of a tick's angle, and one tenth more follows
// the tick it stops). The gear joint that turns a foot-bot is far stronger
// than the pivot that drives it, which ramps (ramped_drive, with drive_ramp).
constexpr double kCommandLag = 0.1;

// The distance a drive from speed_before to speed_now covers in a tick: each
// sub-step the body moves at the speed it had (chipmunk moves the bodies before
// it solves the joints), then the wheels' pivot pulls body and gripper towards
// the new speed with at most the wheel force. From rest at 16 ticks a second
// that is 8.046 mm of a full tick's 10 (ARGoS's lone foot-bot: 8.046 mm), and
// stopping, 1.954 mm more; at DDSA's 32 ticks, 3.308 mm of 5.
double ramped_drive(double speed_before, double speed_now, const ContactSettings& body) {
  const double sub_step = body.tick_seconds / body.sub_steps;
  const double most_change = body.wheel_force / (body.mass + body.gripper_mass) * sub_step;
  double speed = speed_before, distance = 0.0;
  for (int step = 0; step < body.sub_steps; ++step) {
    distance += speed * sub_step;
    speed += std::clamp(speed_now - speed, -most_change, most_change);
  }
  return distance;
}

double wrap_angle(double angle) {
  if (angle >= -kPi && angle <= kPi) return angle;  // the common case, without fmod
  angle = std::fmod(angle, 2 * kPi);
  if (angle > kPi) angle -= 2 * kPi;
  if (angle < -kPi) angle += 2 * kPi;
  return angle;
}

std::uint64_t mix_hash(std::uint64_t hash, std::uint64_t value) {
  for (int byte = 0; byte < 8; ++byte) {
    hash ^= (value >> (8 * byte)) & 0xff;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

NavigationSettings navigation_settings(const Scenario& scenario) {
  NavigationSettings settings;
  settings.ticks_per_second = scenario.ticks_per_second;
  settings.forward_speed = scenario.forward_speed;
  settings.rotation_speed = scenario.rotation_speed;
  settings.search_step = scenario.search_step;
  settings.arrival_tolerance = scenario.arrival_tolerance;
  settings.heading_tolerance = scenario.heading_tolerance;
  settings.target_limit = scenario.half_size() - scenario.robot_radius;
  return settings;
}

int decision_ticks(const Scenario& scenario) {
  return std::max(1, static_cast<int>(std::lround(scenario.decision_period * scenario.ticks_per_second)));
}

std::variant<CpfaController, DdsaController> make_controller(const Strategy& strategy, const Scenario& scenario) {
  CpfaSettings cpfa;
  cpfa.navigation = navigation_settings(scenario);
  cpfa.decision_ticks = decision_ticks(scenario);
  if (const auto* parameters = std::get_if<CpfaParameters>(&strategy))
    return CpfaController(*parameters, scenario.robots, cpfa);
  if (const auto* adma = std::get_if<AdmaSettings>(&strategy)) return CpfaController(*adma, scenario.robots, cpfa);
  const auto& ddsa = std::get<DdsaSettings>(strategy);
  DdsaControllerSettings settings;
  settings.navigation = navigation_settings(scenario);
  settings.navigation.arrival_tolerance = ddsa.arrival_tolerance;
  settings.navigation.heading_tolerance = ddsa.heading_tolerance;
  settings.searcher_gap = ddsa.searcher_gap;
  settings.circuits = ddsa.circuits;
  return DdsaController(scenario.robots, settings);
}

// Random streams: placements have their own, so every strategy run with the
// same seed sees the same resources; each robot has its own.
constexpr std::uint64_t kPlacementStream = 1;
constexpr std::uint64_t kRobotStreamBase = 1000;

class Stopwatch {
 public:
  explicit Stopwatch(bool on) : on_(on) {
    if (on_) start_ = std::chrono::steady_clock::now();
  }
  void lap(double& total) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    total += std::chrono::duration<double>(now - start_).count();
    start_ = now;
  }

 private:
  bool on_;
  std::chrono::steady_clock::time_point start_;
};

// The sensors of the ring whose rays can reach a disc of radius `body` at
// (dx, dy) from the robot's centre (heading (ux, uy)): sensors first .. first
// + count - 1, modulo 24. The rays are radial, so a ray misses when its angle
// from the disc's bearing exceeds asin(body / distance); a milliradian of
// margin keeps every ray that could graze it, so pruning the others changes
// no reading. Bodies closer than touching are checked with every sensor.
struct SensorWindow {
  int first;
  int count;
};

SensorWindow sensors_facing(double dx, double dy, double ux, double uy, double distance_squared, double body) {
  constexpr SensorWindow kAllSensors{0, kProximitySensors};
  constexpr double kMargin = 1e-3;
  if (distance_squared < 4 * body * body) return kAllSensors;
  const double bearing = std::atan2(-dx * uy + dy * ux, dx * ux + dy * uy);  // in the robot's frame
  const double half_width = std::asin(body / std::sqrt(distance_squared)) + kMargin;
  // Sensor k points at kFirstSensorAngle + k * kSensorSpacing.
  const double low = (bearing - half_width - kFirstSensorAngle) / kSensorSpacing;
  const double high = (bearing + half_width - kFirstSensorAngle) / kSensorSpacing;
  const int first = static_cast<int>(std::ceil(low));
  const int last = static_cast<int>(std::floor(high));
  if (last < first) return {0, 0};
  return {(first % kProximitySensors + kProximitySensors) % kProximitySensors, last - first + 1};
}

}  // namespace

// ---- The robot's sensors and actuators -------------------------------------

ProximityVector RobotIo::look() { return world_.sense_proximity(index()); }
double RobotIo::arena_half_size() const { return world_.scenario_.half_size(); }
Random& RobotIo::random() { return world_.robot_random_[robot_]; }
const PheromoneBoard& RobotIo::nest_pheromones() const { return world_.pheromones_; }

int RobotIo::pick_up() {
  const std::size_t i = robot_;
  if (world_.carrying_[i]) return -1;
  const int resource = world_.find_resource_in_reach(index());
  if (resource < 0) return -1;
  world_.resources_.remove(resource);
  world_.carrying_[i] = 1;
  return world_.resources_.count_within(x(), y(), world_.scenario_.survey_radius);
}

int RobotIo::resources_near(double radius) const { return world_.resources_.count_within(x(), y(), radius); }

bool RobotIo::deliver() {
  const std::size_t i = robot_;
  if (!world_.carrying_[i] || !at_nest()) return false;
  world_.carrying_[i] = 0;
  ++world_.delivered_;
  world_.delivery_hash_ = mix_hash(mix_hash(world_.delivery_hash_, static_cast<std::uint64_t>(world_.tick_)),
                                   static_cast<std::uint64_t>(robot_));
  return true;
}

void RobotIo::lay_pheromone(double x, double y, double laid_time, double decay_rate) {
  if (!at_nest()) return;
  world_.pheromones_.lay(x, y, laid_time, decay_rate);
  ++world_.pheromones_laid_;
}

void RobotIo::record_collision() { ++world_.collisions_; }
void RobotIo::record_site_fidelity_return() { ++world_.site_fidelity_returns_; }
void RobotIo::record_decision(DecisionPoint point, double stimulus, StrategyChoice choice) {
  ++(choice == StrategyChoice::uniform ? world_.uniform_choices_ : world_.clustered_choices_);
  if (world_.record_decisions_) world_.decisions_.push_back({world_.tick_, index(), point, stimulus, choice});
}

// ---- The world ---------------------------------------------------------------

Scenario effective_scenario(const Scenario& scenario, const Strategy& strategy) {
  Scenario effective = scenario;
  if (const auto* ddsa = std::get_if<DdsaSettings>(&strategy)) effective.ticks_per_second = ddsa->ticks_per_second;
  return effective;
}

void check_motion(const Scenario& scenario, const Strategy& strategy, const std::string& source) {
  if (const auto* ddsa = std::get_if<DdsaSettings>(&strategy))
    check_motion(scenario, ddsa->ticks_per_second, ddsa->arrival_tolerance, ddsa->heading_tolerance,
                 source + " (DDSA's ticks_per_second and tolerances with the scenario's speeds)");
}

World::World(const Scenario& scenario, const Strategy& strategy, Distribution distribution, std::uint64_t seed)
    : scenario_(effective_scenario(scenario, strategy)),
      controller_(make_controller(strategy, scenario_)),
      placement_random_(derive_seed(seed, kPlacementStream)) {
  const auto robots = static_cast<std::size_t>(scenario_.robots);
  for (std::size_t i = 0; i < robots; ++i) robot_random_.emplace_back(derive_seed(seed, kRobotStreamBase + i));
  for (auto* array : {&x_, &y_, &heading_, &direction_y_}) array->assign(robots, 0.0);
  direction_x_.assign(robots, 1.0);
  direction_stale_.assign(robots, 0);
  for (int k = 0; k < kProximitySensors; ++k) {
    const double angle = kFirstSensorAngle + k * kSensorSpacing;
    sensor_directions_[static_cast<std::size_t>(k)] = {std::cos(angle), std::sin(angle)};
  }
  wheels_.assign(robots, Wheels::stopped);
  previous_wheels_.assign(robots, Wheels::stopped);
  for (auto* array : {&velocity_x_, &velocity_y_, &body_velocity_x_, &body_velocity_y_, &target_x_, &target_y_,
                      &spin_, &turn_, &gripper_x_, &gripper_y_, &next_x_, &next_y_, &distance_, &driven_})
    array->assign(robots, 0.0);
  in_contact_.assign(robots, 0);
  crowd_.reserve(robots);
  contacts_.reserve(8 * robots);
  partners_.resize(2 * kNeighbourCapacity);
  activity_.assign(robots, Activity::departing);
  carrying_.assign(robots, 0);
  robot_clear_until_.assign(robots, -1);
  resource_clear_until_.assign(robots, -1);
  neighbours_.assign(robots * kNeighbourCapacity, -1);
  neighbour_count_.assign(robots, 0);
  neighbours_tick_.assign(robots, -1);

  step_per_tick_ = scenario_.forward_speed / scenario_.ticks_per_second;
  turn_per_tick_ = 2 * scenario_.rotation_speed / scenario_.wheel_base / scenario_.ticks_per_second;
  ContactSettings contact;
  contact.radius = scenario_.robot_radius;
  contact.friction = scenario_.contact_friction;
  contact.chipmunk = scenario_.chipmunk_contacts == 1;
  contact.tick_seconds = 1.0 / scenario_.ticks_per_second;
  tabulate_motion(contact);
  body_limit_ = scenario_.half_size() - scenario_.robot_radius;
  // A ray reaches obstacle_range past its robot's rim; another robot's gripper reaches gripper_radius past
  // the other's rim.
  sensing_reach_ = 2 * scenario_.robot_radius + scenario_.obstacle_range + scenario_.gripper_radius;
  contact_reach_ = 2 * scenario_.robot_radius + 2 * step_per_tick_ * (1 + 1e-6) + 1e-9;
  looks_cover_contacts_ = sensing_reach_ > contact_reach_;
  // The solver works a sub-step at a time (the whole tick when contact_sub_steps is 1).
  ContactSettings sub_step = contact;
  sub_step.tick_seconds = contact.tick_seconds / scenario_.contact_sub_steps;
  contact_solver_.configure(sub_step, scenario_.robots);
  decision_ticks_ = decision_ticks(scenario_);
  const double neighbourhood = sensing_reach_ + 2 * step_per_tick_;
  robot_index_.configure(scenario_.robots, neighbourhood * 1.05, /*with_cells=*/true);
  coarse_robot_index_.configure(scenario_.robots, 3 * neighbourhood * 1.05);
  const double query = std::max({scenario_.survey_radius, scenario_.pickup_range, scenario_.pile_grid,
                                 scenario_.resource_spacing});
  resources_.configure(scenario_.half_size(), query, scenario_.resources);
  resource_far_distance_ = query;
  pheromones_.reserve(static_cast<std::size_t>(scenario_.resources) + robots);
  place_start_grid();
  robot_index_.insert_all(x_.data(), y_.data(), scenario_.robots);
  coarse_robot_index_.insert_all(x_.data(), y_.data(), scenario_.robots);
  static_assert(kAllPairsRobots <= kRobotsWithinLimit);
  all_pairs_ = scenario_.robots <= kAllPairsRobots;
  place_initial_resources(distribution);
  robot_arrays_ = {x_.data(), y_.data(), heading_.data(), carrying_.data(), wheels_.data(), activity_.data(),
                   robot_clear_until_.data(), &proximity_shortcuts_, &tick_, scenario_.ticks_per_second,
                   scenario_.nest_radius * scenario_.nest_radius};
}

void World::place_start_grid() {
  const Scenario& s = scenario_;
  for (int i = 0; i < s.robots; ++i) {
    const int column = i % s.start_columns;
    const int row = i / s.start_columns;
    // ARGoS's grid places entity 0 at the +x, +y corner and fills each row
    // towards -x, so a partial last row sits at the +x end.
    x_[static_cast<std::size_t>(i)] = ((s.start_columns - 1) / 2.0 - column) * s.start_spacing;
    y_[static_cast<std::size_t>(i)] = ((s.start_rows - 1) / 2.0 - row) * s.start_spacing;
    heading_[static_cast<std::size_t>(i)] = 0.0;  // all facing +x (direction (1, 0))
  }
}

void World::place_initial_resources(Distribution distribution) {
  current_distribution_ = place_start_resources(resources_, distribution, scenario_, placement_random_);
  initial_distribution_ = current_distribution_;
  initial_resources_ = resources_.placed();
  for (int i = 0; i < resources_.placed(); ++i)
    if (resources_.count_within(resources_.x(i), resources_.y(i), scenario_.survey_radius, i) == 0)
      ++initially_isolated_;
  if (distribution == Distribution::jumble)
    next_redistribution_tick_ = std::llround(scenario_.jumble_period * scenario_.ticks_per_second);
}

StrategyChoice World::robot_strategy(int robot) const {
  if (const auto* cpfa = std::get_if<CpfaController>(&controller_)) return cpfa->strategy_of(robot);
  return StrategyChoice::uniform;
}

bool World::finished() const { return tick_ >= scenario_.total_ticks() || resources_.remaining() == 0; }

void World::run_until(std::int64_t tick) {
  while (tick_ < tick && !finished()) step();
}

void World::step() {
  Stopwatch stopwatch(profiling_);
  ++tick_;
  if (!indexes_current_ && !all_pairs()) {
    robot_index_.insert_all(x_.data(), y_.data(), scenario_.robots);
    coarse_robot_index_.insert_all(x_.data(), y_.data(), scenario_.robots);
    indexes_current_ = true;
  }
  apply_physics();
  stopwatch.lap(profile_.physics);
  run_loop_functions();
  stopwatch.lap(profile_.loop);
  run_controllers();
  stopwatch.lap(profile_.control);
  if (trail_seconds_ > 0 && tick_ % scenario_.ticks_per_second == 0) record_trail_sample();
}

double World::drive_per_tick(Wheels wheels) const {
  if (wheels == Wheels::forward) return step_per_tick_;
  if (wheels == Wheels::backward) return -step_per_tick_;
  return 0.0;
}

double World::turn_per_tick(Wheels wheels) const {
  if (wheels == Wheels::turn_left) return turn_per_tick_;
  if (wheels == Wheels::turn_right) return -turn_per_tick_;
  return 0.0;
}

// A tick's drive and turn for each pair of commands (the last tick's, this tick's): the turn is taken up one
// tenth of a tick late, the drive too or, with drive_ramp, as ramped_drive ramps it. A table, so that a
// tick's motion is two loads, not a branch per command.
void World::tabulate_motion(const ContactSettings& body) {
  static_assert(static_cast<std::size_t>(Wheels::turn_right) + 1 == kWheelCommands);
  const double per_second = scenario_.ticks_per_second;
  for (std::size_t before = 0; before < kWheelCommands; ++before) {
    for (std::size_t now = 0; now < kWheelCommands; ++now) {
      const auto before_wheels = static_cast<Wheels>(before), now_wheels = static_cast<Wheels>(now);
      double distance = drive_per_tick(now_wheels), angle = turn_per_tick(now_wheels);
      if (now != before) {
        distance = scenario_.drive_ramp == 1
                       ? ramped_drive(drive_per_tick(before_wheels) * per_second, distance * per_second, body)
                       : kCommandLag * drive_per_tick(before_wheels) + (1 - kCommandLag) * distance;
        angle = kCommandLag * turn_per_tick(before_wheels) + (1 - kCommandLag) * angle;
      }
      motion_by_commands_[before][now] = {distance, angle};
    }
  }
}

void World::apply_physics() {
  // Bodies move at once, as in ARGoS: every robot's motion is planned from
  // the tick's start; a robot provably alone moves as commanded at once, the
  // others' contacts are solved together (sim/body_contacts.hpp).
  crowd_.clear();
  for (int robot = 0; robot < scenario_.robots; ++robot) {
    if (!profiling_) {
      plan_motion(robot);
      continue;
    }
    const bool alone = tick_ <= robot_clear_until_[static_cast<std::size_t>(robot)];
    const auto start = std::chrono::steady_clock::now();
    plan_motion(robot);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    (alone ? profile_.lone_seconds : profile_.crowd_seconds) += std::max(0.0, seconds - clock_cost_);
  }
  // A crowd's looks scan the cell list: sorting it costs a pass over the robots, which pays only when
  // most of them look.
  scan_cells_ = 2 * crowd_.size() > static_cast<std::size_t>(scenario_.robots);
  if (crowd_.empty()) return;
  Stopwatch stopwatch(profiling_);
  move_crowd();
  if (scan_cells_ && fast() && !all_pairs()) find_crowd_neighbours();  // all_pairs() keeps no index
  stopwatch.lap(profile_.crowd_seconds);
}

// Every robot's neighbours within sensing reach for this tick's looks, from one search for the pairs
// (bodies do not move again before the looks). A look takes its list as it is where the hash's scan
// would find the same robots once each: the count, the rays' hits and the contacts do not depend on
// the order.
void World::find_crowd_neighbours() {
  std::fill(neighbour_count_.begin(), neighbour_count_.end(), 0);
  const auto add = [&](int robot, int other) {
    const auto i = static_cast<std::size_t>(robot);
    const int n = neighbour_count_[i]++;
    if (n < kNeighbourCapacity) neighbours_[i * kNeighbourCapacity + static_cast<std::size_t>(n)] = other;
  };
  for (const auto& [first, second] : robot_index_.pairs_within(x_.data(), y_.data(), sensing_reach_ * sensing_reach_)) {
    add(first, second);
    add(second, first);
  }
  neighbours_found_tick_ = tick_;
}

// This tick's wheel command, taken up one tenth of a tick late: the planned
// velocity and turn. A robot that no other can touch this tick moves now.
// A lone robot's physics is this and the few functions it calls, all inlined
// into the physics loop (GCC kept them calls: 0.95-0.97 of the default hour).
[[gnu::always_inline]] inline void World::plan_motion(int robot) {
  const auto i = static_cast<std::size_t>(robot);
  const Wheels now = wheels_[i], before = previous_wheels_[i];
  previous_wheels_[i] = now;
  const TickMotion motion = motion_by_commands_[static_cast<std::size_t>(before)][static_cast<std::size_t>(now)];
  const double distance = motion.distance, angle = motion.angle;
  const double per_second = scenario_.ticks_per_second;
  double velocity_x = 0.0, velocity_y = 0.0;
  if (distance == 0.0 && direction_stale_[i]) {
    // Turning in place: a zero velocity along the heading, its sign known without the sines
    // (sim/signed_zero.hpp), so the heading's direction stays stale until a drive or a look needs it.
    velocity_x = zero_times_cos(distance * per_second, heading_[i]);
    velocity_y = zero_times_sin(distance * per_second, heading_[i]);
  } else {
    refresh_direction(i);
    velocity_x = distance * per_second * direction_x_[i];
    velocity_y = distance * per_second * direction_y_[i];
  }
  const bool alone = proximity_shortcuts_ && tick_ <= robot_clear_until_[i];
  if (alone) return move_freely(robot, distance, angle, velocity_x, velocity_y);
  velocity_x_[i] = velocity_x, velocity_y_[i] = velocity_y;
  turn_[i] = angle;
  distance_[i] = distance;
  target_x_[i] = velocity_x, target_y_[i] = velocity_y;
  spin_[i] = angle * per_second;
  crowd_.push_back(robot);
}

// A robot that touches no one this tick: it drives and turns as commanded
// (the same arithmetic whether it was proved alone or found no contact).
[[gnu::always_inline]] inline void World::move_freely(int robot, double distance, double angle, double velocity_x, double velocity_y) {
  const auto i = static_cast<std::size_t>(robot);
  if (distance != 0.0 && !drive(robot, distance)) velocity_x = velocity_y = 0.0;  // the arena's edge
  body_velocity_x_[i] = velocity_x, body_velocity_y_[i] = velocity_y;
  if (angle != 0.0) rotate(robot, angle);
}

// A crowd robot without contacts this tick: as commanded.
void World::move_freely(int robot) {
  const auto i = static_cast<std::size_t>(robot);
  move_freely(robot, distance_[i], turn_[i], velocity_x_[i], velocity_y_[i]);
}

// The robots that may touch another this tick: their contacts are solved from
// the velocities they had at the end of the last tick (a pushed body keeps
// its momentum), the rest drive as commanded.
void World::move_crowd() {
  find_contacts();
  for (const int robot : crowd_) in_contact_[static_cast<std::size_t>(robot)] = 0;
  for (const auto& contact : contacts_) {
    in_contact_[static_cast<std::size_t>(contact.first)] = 1;
    in_contact_[static_cast<std::size_t>(contact.second)] = 1;
  }
  for (const int robot : crowd_) {
    const auto i = static_cast<std::size_t>(robot);
    if (in_contact_[i]) velocity_x_[i] = body_velocity_x_[i], velocity_y_[i] = body_velocity_y_[i];
  }
  if (contacts_.empty()) {
    for (const int robot : crowd_) move_freely(robot);
    return;
  }
  solve_crowd_in_sub_steps();
  // chipmunk pushes overlapping shapes apart only beyond its 10 cm slop, which foot-bots never reach.
  if (!contact_solver_.settings().chipmunk) contact_solver_.separate(contacts_, next_x_.data(), next_y_.data());
  const double seconds = 1.0 / scenario_.ticks_per_second;
  for (const int robot : crowd_) {
    const auto i = static_cast<std::size_t>(robot);
    if (!in_contact_[i]) {
      move_freely(robot);
      continue;
    }
    double dx = next_x_[i] - x_[i], dy = next_y_[i] - y_[i];
    // No body moves farther than a robot drives in a tick: what the
    // clearance bounds rest on.
    double distance = std::hypot(dx, dy);
    if (distance > step_per_tick_) {
      dx *= step_per_tick_ / distance, dy *= step_per_tick_ / distance;
      distance = std::hypot(dx, dy);  // the clamped step's own length, rounding and all
    }
    const double x = x_[i] + dx, y = y_[i] + dy;
    if (std::abs(x) > body_limit_ || std::abs(y) > body_limit_) {
      body_velocity_x_[i] = body_velocity_y_[i] = 0.0;
    } else {
      body_velocity_x_[i] = dx / seconds, body_velocity_y_[i] = dy / seconds;
      if (dx != 0.0 || dy != 0.0) place(robot, x, y, distance);
    }
    if (turn_[i] != 0.0) rotate(robot, turn_[i]);
  }
}

// dynamics2d's sub-steps: the tick's contacts solved and the bodies moved contact_sub_steps times, each
// time from where the last left them (the pairs' normals and gaps afresh, the wheels' impulse a sub-step's
// share), as chipmunk steps its space ten times a tick. The pairs are the tick's: no body moves farther
// than a drive step in the tick, so no other pair can meet.
void World::solve_crowd_in_sub_steps() {
  const int steps = scenario_.contact_sub_steps;
  const double seconds = 1.0 / scenario_.ticks_per_second / steps;
  const double touching = 2 * scenario_.robot_radius;
  for (const int robot : crowd_) {
    const auto i = static_cast<std::size_t>(robot);
    next_x_[i] = x_[i], next_y_[i] = y_[i];
  }
  for (int step = 0; step < steps; ++step) {
    if (step > 0) {
      for (auto& contact : contacts_) {
        const auto a = static_cast<std::size_t>(contact.first), b = static_cast<std::size_t>(contact.second);
        const double dx = next_x_[b] - next_x_[a], dy = next_y_[b] - next_y_[a];
        const double distance = std::sqrt(dx * dx + dy * dy);
        if (distance == 0) continue;  // the last normal stands
        contact.normal_x = dx / distance, contact.normal_y = dy / distance, contact.gap = distance - touching;
      }
    }
    contact_solver_.begin_step(tick_ * steps + step);
    contact_solver_.solve(contacts_, target_x_.data(), target_y_.data(), spin_.data(), velocity_x_.data(),
                          velocity_y_.data());
    for (const int robot : crowd_) {
      const auto i = static_cast<std::size_t>(robot);
      if (in_contact_[i]) next_x_[i] += velocity_x_[i] * seconds, next_y_[i] += velocity_y_[i] * seconds;
    }
  }
}

// Pairs of crowd robots whose bodies can meet within the tick (their rims
// closer than two drive steps), in robot order: the crowd is in robot order,
// and each robot's partners above it are sorted, each once (the index visits
// a bucket two of its nine cells share twice).
void World::find_contacts() {
  contacts_.clear();
  const double radius = scenario_.robot_radius;
  const double reach_squared = contact_reach_ * contact_reach_;
  for (const int robot : crowd_) {
    const auto i = static_cast<std::size_t>(robot);
    // Every candidate is written to the next free place and kept if it is a partner: no branch on the
    // distance, which mispredicts in a crowd.
    std::size_t found = 0;
    visit_contact_candidates(robot, [&](int other) {
      if (found == partners_.size()) partners_.resize(2 * found + 8);
      const auto j = static_cast<std::size_t>(other);
      const double dx = x_[j] - x_[i], dy = y_[j] - y_[i];
      const double distance_squared = dx * dx + dy * dy;
      partners_[found] = other;
      found += static_cast<std::size_t>((other > robot) & (distance_squared < reach_squared) & (distance_squared != 0));
    });
    if (found == 0) continue;
    const auto first = partners_.begin(), last = first + static_cast<std::ptrdiff_t>(found);
    for (auto p = first + 1; p < last; ++p)  // insertion sort: a robot has a few partners
      for (auto q = p; q > first && *(q - 1) > *q; --q) std::iter_swap(q - 1, q);
    for (auto p = first; p < last; ++p) {
      if (p > first && *p == *(p - 1)) continue;
      const auto j = static_cast<std::size_t>(*p);
      const double dx = x_[j] - x_[i], dy = y_[j] - y_[i];
      const double distance = std::sqrt(dx * dx + dy * dy);
      contacts_.push_back({robot, *p, dx / distance, dy / distance, distance - 2 * radius});
    }
  }
}

// The robots a crowd robot may touch this tick: those its last look found within sensing reach when that
// look was at the last tick (the fast engine), else those in the index's 3 x 3 cells. Either way a
// superset of the bodies within contact reach, in any order (find_contacts sorts them).
template <typename Visit>
void World::visit_contact_candidates(int robot, Visit&& visit) {
  const auto i = static_cast<std::size_t>(robot);
  if (fast() && neighbours_tick_[i] == tick_ - 1 && looks_cover_contacts_) {
    const int* list = neighbours_.data() + i * kNeighbourCapacity;
    for (int n = 0; n < neighbour_count_[i]; ++n) visit(list[n]);
    return;
  }
  if (all_pairs()) return visit_robots_within(robot, contact_reach_, visit);
  robot_index_.visit_near(x_[i], y_[i], visit);
}

// The robots within `reach` of `robot`, each once, in index order.
template <typename Visit>
void World::visit_robots_within(int robot, double reach, Visit&& visit) {
  const RobotsWithin near = robots_within(x_.data(), y_.data(), scenario_.robots, robot, reach * reach);
  for (std::uint64_t bits = near.robots; bits != 0; bits &= bits - 1) visit(std::countr_zero(bits));
}

void World::enable_profiling(bool on) {
  profiling_ = on;
  if (!on || clock_cost_ > 0) return;
  // The smallest of many back-to-back readings: what a timed robot adds.
  double cheapest = 1.0;
  for (int k = 0; k < 1000; ++k) {
    const auto start = std::chrono::steady_clock::now();
    cheapest = std::min(cheapest, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  clock_cost_ = cheapest;
}

[[gnu::always_inline]] inline void World::rotate(int robot, double angle) {
  const auto i = static_cast<std::size_t>(robot);
  heading_[i] = wrap_angle(heading_[i] + angle);
  direction_stale_[i] = 1;  // recomputed when next needed: turns come in runs
}

[[gnu::always_inline]] inline void World::refresh_direction(std::size_t robot) {
  if (!direction_stale_[robot]) return;
  // One read of the heading, so the compiler makes both of one sincos call (glibc's sincos gives
  // cos's and sin's results to the bit).
  const double heading = heading_[robot];
  direction_x_[robot] = std::cos(heading);
  direction_y_[robot] = std::sin(heading);
  direction_stale_[robot] = 0;
}

// A robot that no other body can reach this tick drives as commanded; false
// when the arena's edge stops it (it stays where it is).
[[gnu::always_inline]] inline bool World::drive(int robot, double distance) {
  const auto i = static_cast<std::size_t>(robot);
  const double x = x_[i] + direction_x_[i] * distance;
  const double y = y_[i] + direction_y_[i] * distance;
  if (std::abs(x) > body_limit_ || std::abs(y) > body_limit_) return false;
  place(robot, x, y, std::abs(distance));
  return true;
}

[[gnu::always_inline]] inline void World::place(int robot, double x, double y, double distance) {
  const auto i = static_cast<std::size_t>(robot);
  x_[i] = x;
  y_[i] = y;
  driven_[i] += distance;
  if (all_pairs()) {
    indexes_current_ = false;
    return;
  }
  robot_index_.update(robot, x, y);
  coarse_robot_index_.update(robot, x, y);
}

ProximityVector World::sense_proximity(int robot) {
  return fast() ? sense_proximity_fast(robot) : sense_proximity_reference(robot);
}

// The reference's reading with the same arithmetic for every ray, all 24 cast at once at each neighbour
// in reach (sim/proximity_ring.hpp) instead of the reference's few chosen by bearing; the neighbours found
// are kept for the next physics phase's contacts.
ProximityVector World::sense_proximity_fast(int robot) {
  const auto i = static_cast<std::size_t>(robot);
  ProximityVector reading;
  if (tick_ <= robot_clear_until_[i]) return reading;
  const double x = x_[i], y = y_[i];
  static_assert(kProximitySensors == kRingRays);
  std::array<double, kProximitySensors> hit;
  hit.fill(std::numeric_limits<double>::infinity());
  // This tick's neighbours found already (find_crowd_neighbours), if not so many that the reference must
  // look. With some robot in reach the closest distance cannot prove the robot alone, so it is not needed.
  const int listed = neighbour_count_[i];
  if (neighbours_found_tick_ == tick_ && listed > 0 && listed <= kNeighbourCapacity) {
    neighbours_tick_[i] = tick_;
    refresh_direction(i);
    const std::uint32_t seen = cast_ring_at_neighbours(robot, neighbours_.data() + i * kNeighbourCapacity, listed, hit);
    if (seen == 0) return reading;
    robot_clear_until_[i] = -1;
    return reading_of(hit, seen);
  }
  const double reach_squared = sensing_reach_ * sensing_reach_;
  // Without a branch on the distance (in a crowd it mispredicts): every robot visited is written to the
  // next free slot and counted if within reach; the slot past the capacity takes the overflow's writes.
  // The closest squared distance is kept as its bits: squares are never negative (nor -0, nor NaN), and
  // non-negative doubles order as their bits do, so an integer minimum (a shorter chain) is the same.
  std::array<int, kNeighbourCapacity + 1> neighbours;
  int count = 0;
  constexpr std::uint64_t kInfinityBits = std::bit_cast<std::uint64_t>(std::numeric_limits<double>::infinity());
  std::uint64_t closest_bits = kInfinityBits;
  const auto visit = [&](int other, double ox, double oy) {
    const double distance_squared = (ox - x) * (ox - x) + (oy - y) * (oy - y);
    const bool other_robot = other != robot;
    closest_bits = std::min(closest_bits, other_robot ? std::bit_cast<std::uint64_t>(distance_squared) : kInfinityBits);
    neighbours[static_cast<std::size_t>(std::min(count, kNeighbourCapacity))] = other;
    count += static_cast<int>(other_robot & (distance_squared < reach_squared));
  };
  // The cell list visits the hash's robots (its buckets are the hash's), in another order, which reaches
  // nothing: the closest distance, the count and the rays' hits are minima, counts and unions.
  if (all_pairs()) {
    const RobotsWithin near = robots_within(x_.data(), y_.data(), scenario_.robots, robot, reach_squared);
    closest_bits = std::bit_cast<std::uint64_t>(near.closest_squared);
    count = std::popcount(near.robots);
    if (count <= kNeighbourCapacity) {
      int n = 0;
      for (std::uint64_t bits = near.robots; bits != 0; bits &= bits - 1) neighbours[n++] = std::countr_zero(bits);
    }
  } else if (scan_cells_) {
    robot_index_.sort_cells(x_.data(), y_.data());
    robot_index_.visit_cells_near(x, y, visit);
  } else {
    robot_index_.visit_near(x, y, [&](int other) {
      visit(other, x_[static_cast<std::size_t>(other)], y_[static_cast<std::size_t>(other)]);
    });
  }
  const double closest_squared = std::bit_cast<double>(closest_bits);
  if (count > kNeighbourCapacity) {
    neighbours_tick_[i] = -1;
    return sense_proximity_reference(robot);
  }
  std::copy_n(neighbours.begin(), count, neighbours_.begin() + static_cast<std::ptrdiff_t>(i * kNeighbourCapacity));
  neighbour_count_[i] = count;
  neighbours_tick_[i] = tick_;
  // Each ray keeps its nearest hit: a minimum, the same in any order. Every ray is cast at every
  // neighbour in reach, as the reference would without its sensor window.
  std::uint32_t seen = 0;
  if (count > 0) {
    refresh_direction(i);  // the rays need the heading's direction; a look that finds no one does not
    seen = cast_ring_at_neighbours(robot, neighbours.data(), count, hit);
  }
  if (seen != 0) {
    robot_clear_until_[i] = -1;
    return reading_of(hit, seen);
  }
  remember_robot_clearance(robot, closest_squared);
  return reading;
}

// The robot's 24 rays in the world frame, cast at each neighbour's body and gripper; the rays that hit
// anything.
std::uint32_t World::cast_ring_at_neighbours(int robot, const int* neighbours, int count,
                                             std::array<double, kProximitySensors>& hit) {
  const auto i = static_cast<std::size_t>(robot);
  const double body = scenario_.robot_radius, range = scenario_.obstacle_range;
  RingRays rays;
  build_ring_rays(x_[i], y_[i], direction_x_[i], direction_y_[i], sensor_directions_, body, rays);
  std::uint32_t seen = cast_ring_at_discs(rays, x_.data(), y_.data(), neighbours, count, body, range, hit);
  if (scenario_.gripper_radius == 0.0) return seen;
  for (int n = 0; n < count; ++n) locate_gripper(neighbours[n]);
  return seen | cast_ring_at_discs(rays, gripper_x_.data(), gripper_y_.data(), neighbours, count,
                                   scenario_.gripper_radius, range, hit);
}

// The centre of the robot's gripper disc, on the front of its rim, into gripper_x_, gripper_y_.
void World::locate_gripper(int robot) {
  const auto i = static_cast<std::size_t>(robot);
  refresh_direction(i);
  gripper_x_[i] = x_[i] + scenario_.robot_radius * direction_x_[i];
  gripper_y_[i] = y_[i] + scenario_.robot_radius * direction_y_[i];
}

// Sensor k's ray from a robot at (x, y) heading (ux0, uy0) against the disc of
// radius `disc` at (ox, oy): keeps the nearer hit within range; true when it hit.
bool World::cast_ray(int k, double x, double y, double ux0, double uy0, double ox, double oy, double disc,
                     std::array<double, kProximitySensors>& hit) const {
  const double body = scenario_.robot_radius;
  const auto& sensor = sensor_directions_[static_cast<std::size_t>(k)];
  const SensorRay ray = sensor_ray(x, y, ux0, uy0, sensor[0], sensor[1], body);
  const double along = ray_to_disc(ray.origin_x, ray.origin_y, ray.direction_x, ray.direction_y, ox, oy, disc);
  if (along > scenario_.obstacle_range || along >= hit[static_cast<std::size_t>(k)]) return false;
  hit[static_cast<std::size_t>(k)] = along;
  return true;
}

// The ring's summed reading from each sensor's nearest hit: the sensors of `seen` (bit k: sensor k,
// whose hit is within range), in sensor order.
ProximityVector World::reading_of(const std::array<double, kProximitySensors>& hit, std::uint32_t seen) const {
  ProximityVector reading;
  std::array<double, kProximitySensors> values;
  ring_readings(hit, values);
  for (; seen != 0; seen &= seen - 1) {
    const auto k = static_cast<std::size_t>(std::countr_zero(seen));
    const double value = values[k];
    reading.x += value * sensor_directions_[k][0];
    reading.y += value * sensor_directions_[k][1];
  }
  reading.x /= kProximitySensors;
  reading.y /= kProximitySensors;
  return reading;
}

ProximityVector World::sense_proximity_reference(int robot) {
  const auto i = static_cast<std::size_t>(robot);
  ProximityVector reading;
  if (proximity_shortcuts_ && tick_ <= robot_clear_until_[i]) return reading;
  refresh_direction(i);
  const double x = x_[i], y = y_[i], ux0 = direction_x_[i], uy0 = direction_y_[i];
  const double body = scenario_.robot_radius;
  double closest_squared = std::numeric_limits<double>::infinity();
  std::array<double, kProximitySensors> hit;
  hit.fill(std::numeric_limits<double>::infinity());
  std::uint32_t seen = 0;
  // A small swarm's fast engine keeps no index: every robot, once (the reading takes minima and unions).
  const auto visit_near = [&](auto&& visit) {
    if (!all_pairs()) return robot_index_.visit_near(x, y, visit);
    for (int other = 0; other < scenario_.robots; ++other) visit(other);
  };
  visit_near([&](int other) {
    if (other == robot) return;
    const double ox = x_[static_cast<std::size_t>(other)], oy = y_[static_cast<std::size_t>(other)];
    const double distance_squared = (ox - x) * (ox - x) + (oy - y) * (oy - y);
    closest_squared = std::min(closest_squared, distance_squared);
    if (distance_squared >= sensing_reach_ * sensing_reach_) return;
    seen |= cast_window(x, y, ux0, uy0, ox, oy, body, hit);
    if (scenario_.gripper_radius == 0.0) return;
    locate_gripper(other);
    const auto j = static_cast<std::size_t>(other);
    seen |= cast_window(x, y, ux0, uy0, gripper_x_[j], gripper_y_[j], scenario_.gripper_radius, hit);
  });
  if (seen != 0) {
    robot_clear_until_[i] = -1;
    return reading_of(hit, seen);
  }
  if (proximity_shortcuts_) remember_robot_clearance(robot, closest_squared);
  return reading;
}

// The rays of a robot at (x, y) heading (ux0, uy0) that can reach the disc of radius `disc` at (ox, oy)
// (all of them without the proximity shortcuts), cast at it; the rays that hit it nearer than before.
std::uint32_t World::cast_window(double x, double y, double ux0, double uy0, double ox, double oy, double disc,
                                 std::array<double, kProximitySensors>& hit) const {
  const double distance_squared = (ox - x) * (ox - x) + (oy - y) * (oy - y);
  const SensorWindow window = proximity_shortcuts_ ? sensors_facing(ox - x, oy - y, ux0, uy0, distance_squared, disc)
                                                   : SensorWindow{0, kProximitySensors};
  std::uint32_t seen = 0;
  for (int n = 0; n < window.count; ++n) {
    const int k = (window.first + n) % kProximitySensors;
    seen |= static_cast<std::uint32_t>(cast_ray(k, x, y, ux0, uy0, ox, oy, disc, hit)) << k;
  }
  return seen;
}

void World::remember_robot_clearance(int robot, double closest_squared) {
  const auto i = static_cast<std::size_t>(robot);
  const double x = x_[i], y = y_[i];
  double closest = 0.0;
  if (all_pairs()) {
    // The look saw every robot, so the nearest is known (bounded, for a swarm of one).
    closest = std::min(std::sqrt(closest_squared), 2 * scenario_.arena_size);
  } else {
    // The fine scan proved nothing within one fine cell; the coarse index (cells
    // three times as wide) finds every robot within one coarse cell.
    const double fine_bound = robot_index_.cell_size();
    if (closest_squared >= fine_bound * fine_bound) {
      coarse_robot_index_.visit_near(x, y, [&](int other) {
        if (other == robot) return;
        const double dx = x_[static_cast<std::size_t>(other)] - x;
        const double dy = y_[static_cast<std::size_t>(other)] - y;
        closest_squared = std::min(closest_squared, dx * dx + dy * dy);
      });
    }
    closest = std::min(std::sqrt(closest_squared), coarse_robot_index_.cell_size());
  }
  // Two robots close in by at most two drive steps a tick: until the gap can
  // have shrunk to the sensing reach, the ring reads zero and no drive can
  // touch anyone. Exact, not an approximation.
  const double slack = closest - sensing_reach_ - 1e-9;
  if (slack <= 0) return;
  robot_clear_until_[i] = tick_ + static_cast<std::int64_t>(std::floor(slack / (2 * step_per_tick_)));
}

int World::find_resource_in_reach(int robot) {
  const auto i = static_cast<std::size_t>(robot);
  if (proximity_shortcuts_ && tick_ <= resource_clear_until_[i]) return -1;
  double nearest = resource_far_distance_;
  const int found = resources_.find_within(x_[i], y_[i], scenario_.pickup_range, &nearest);
  if (found < 0 && proximity_shortcuts_) {
    // Resources do not move and a robot drives at most one step a tick.
    const double slack = std::min(nearest, resource_far_distance_) - scenario_.pickup_range - 1e-9;
    if (slack > 0) resource_clear_until_[i] = tick_ + static_cast<std::int64_t>(std::floor(slack / step_per_tick_));
  }
  return found;
}

void World::run_loop_functions() {
  // CPFA-ARGoS updates pheromone weights every half second and drops those
  // that fell below the threshold.
  if (tick_ % decision_ticks_ == 0) pheromones_.remove_expired(time());
  if (next_redistribution_tick_ < 0 || tick_ < next_redistribution_tick_) return;
  // Jumble: re-place every uncollected resource (not the carried ones) by a
  // freshly drawn basic distribution.
  next_redistribution_tick_ += std::llround(scenario_.jumble_period * scenario_.ticks_per_second);
  const int uncollected = resources_.remaining();
  current_distribution_ = static_cast<BasicDistribution>(placement_random_.below(3));
  resources_.clear();
  place_resources(resources_, uncollected, current_distribution_, scenario_, placement_random_);
  ++redistributions_;
  std::fill(resource_clear_until_.begin(), resource_clear_until_.end(), -1);
}

void World::run_controllers() {
  std::visit(
      [&](auto& controller) {
        for (int robot = 0; robot < scenario_.robots; ++robot) {
          RobotIo io(*this, robot_arrays_, robot);
          if (!profiling_) {
            controller.step(robot, io);
            continue;
          }
          const bool alone = tick_ <= robot_clear_until_[static_cast<std::size_t>(robot)];
          const auto start = std::chrono::steady_clock::now();
          controller.step(robot, io);
          const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          (alone ? profile_.lone_seconds : profile_.crowd_seconds) += std::max(0.0, seconds - clock_cost_);
          ++profile_.robot_ticks;
          if (alone) ++profile_.lone_robot_ticks;
        }
      },
      controller_);
}

RunResult World::result() const {
  RunResult result;
  result.resources_delivered = delivered_;
  const double minutes = time() / 60.0;
  result.deliveries_per_minute = minutes > 0 ? delivered_ / minutes : 0.0;
  result.collisions = collisions_;
  result.pheromones_laid = pheromones_laid_;
  result.site_fidelity_returns = site_fidelity_returns_;
  // Summed robot by robot, so the order robots moved in within a tick
  // (alone ones first) does not reach the last digit.
  for (const double driven : driven_) result.distance_driven += driven;
  result.uniform_strategy_choices = uniform_choices_;
  result.clustered_strategy_choices = clustered_choices_;
  result.initially_isolated_resources = initially_isolated_;
  result.initial_resources = initial_resources_;
  result.placed_distribution = basic_distribution_name(initial_distribution_);
  result.delivery_hash = delivery_hash_;
  return result;
}

void World::record_trails(int seconds) {
  trail_seconds_ = std::max(0, seconds);
  trails_.assign(static_cast<std::size_t>(trail_seconds_) * x_.size(), {0.0, 0.0});
}

void World::record_trail_sample() {
  const std::int64_t second = tick_ / scenario_.ticks_per_second - 1;
  for (std::size_t i = 0; i < x_.size(); ++i)
    trails_[i * static_cast<std::size_t>(trail_seconds_) + static_cast<std::size_t>(second % trail_seconds_)] = {x_[i], y_[i]};
}

std::vector<std::array<double, 2>> World::trail(int robot) const {
  std::vector<std::array<double, 2>> points;
  if (trail_seconds_ == 0) return points;
  const std::int64_t seconds_done = tick_ / scenario_.ticks_per_second;
  const std::int64_t kept = std::min<std::int64_t>(seconds_done, trail_seconds_);
  for (std::int64_t s = seconds_done - kept; s < seconds_done; ++s)
    points.push_back(trails_[static_cast<std::size_t>(robot) * static_cast<std::size_t>(trail_seconds_) +
                             static_cast<std::size_t>(s % trail_seconds_)]);
  return points;
}

}  // namespace forage::sim
