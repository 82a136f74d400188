#include "sim/world.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>
#include <numbers>
#include <variant>

#include "sim/cpfa_controller.hpp"
#include "sim/ddsa_controller.hpp"

namespace forage::sim {

namespace {

constexpr double kPi = std::numbers::pi;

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

std::unique_ptr<Controller> make_controller(const Strategy& strategy, const Scenario& scenario) {
  if (const auto* cpfa = std::get_if<CpfaParameters>(&strategy))
    return std::make_unique<CpfaController>(*cpfa, scenario.robots, scenario.departure_check);
  if (const auto* adma = std::get_if<AdmaSettings>(&strategy))
    return std::make_unique<CpfaController>(*adma, scenario.robots, scenario.departure_check);
  return std::make_unique<DdsaController>(scenario.robots, scenario.searcher_gap);
}

// Random streams: placements have their own, so every strategy run with the
// same seed sees the same resources; each robot has its own.
constexpr std::uint64_t kPlacementStream = 1;
constexpr std::uint64_t kRobotStreamBase = 1000;

// Whole ticks a margin of `slack` metres lasts when it shrinks by `per_tick`
// a tick (0 when there is no margin).
std::uint16_t ticks_within(double slack, double per_tick) {
  return static_cast<std::uint16_t>(std::clamp(std::floor(slack / per_tick), 0.0, 1000.0));
}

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

}  // namespace

// The sensors and actuators of one robot, for one controller call.
class World::Io final : public RobotIo {
 public:
  struct Events {
    bool motion_done, resource_in_reach, timer_fired;
  };
  Io(World& world, int robot, Events events)
      : world_(world), robot_(robot), index_(static_cast<std::size_t>(robot)), events_(events) {}

  double x() const override { return world_.x_[index_]; }
  double y() const override { return world_.y_[index_]; }
  double heading() const override { return world_.heading_[index_]; }
  double time() const override { return world_.time(); }
  bool motion_done() const override { return events_.motion_done; }
  bool resource_in_reach() const override { return events_.resource_in_reach; }
  bool timer_fired() const override { return events_.timer_fired; }
  bool carrying() const override { return world_.carrying_[index_] != 0; }
  bool at_nest() const override {
    const double r = world_.scenario_.nest_radius;
    return x() * x() + y() * y() < r * r;
  }
  double arena_half_size() const override { return world_.scenario_.half_size(); }
  Random& random() override { return world_.robot_random_[index_]; }
  const PheromoneBoard& nest_pheromones() const override { return world_.pheromones_; }

  void travel_to(double x, double y, double arrival_radius) override {
    Motion& motion = world_.motion_[index_];
    motion.kind = MotionKind::travel;
    motion.goal_x = std::clamp(x, -world_.reachable_limit_, world_.reachable_limit_);
    motion.goal_y = std::clamp(y, -world_.reachable_limit_, world_.reachable_limit_);
    motion.arrival_radius = arrival_radius;
    world_.motion_event_[index_] = 0;
    world_.plan_travel(robot_);
  }
  void travel_to_nest() override { travel_to(0.0, 0.0, world_.scenario_.nest_radius * 0.999); }
  void search_step(double heading) override {
    Motion& motion = world_.motion_[index_];
    motion.kind = MotionKind::search_step;
    world_.motion_event_[index_] = 0;
    world_.turn_then_drive(robot_, wrap_angle(heading));
    motion.drive_left = world_.scenario_.search_step;
  }
  void turn_in_place(double angle) override {
    Motion& motion = world_.motion_[index_];
    motion.kind = MotionKind::turn;
    world_.motion_event_[index_] = 0;
    motion.target_heading = wrap_angle(world_.heading_[index_] + angle);
    motion.turn_ticks_left = std::max(1, static_cast<int>(std::ceil(std::abs(angle) / world_.turn_per_tick_)));
    motion.phase = MotionPhase::turning;
  }
  void stop() override {
    world_.motion_[index_] = Motion{};
    world_.motion_event_[index_] = 0;
  }
  void set_searching(bool searching) override {
    if (searching && !world_.searching_[index_]) world_.resource_clear_ticks_[index_] = 0;  // moved since the last look
    world_.searching_[index_] = searching ? 1 : 0;
    if (searching) world_.request_reach_check(index_);
  }
  void set_timer(double seconds) override {
    world_.timer_tick_[index_] =
        seconds < 0 ? -1 : world_.tick_ + std::max<std::int64_t>(1, std::llround(seconds * world_.scenario_.ticks_per_second));
    if (seconds >= 0) world_.earliest_timer_tick_ = std::min(world_.earliest_timer_tick_, world_.timer_tick_[index_]);
  }

  int pick_up() override {
    if (!world_.searching_[index_] || world_.carrying_[index_]) return -1;
    const int resource = world_.resources_.find_within(x(), y(), world_.scenario_.pickup_range);
    if (resource < 0) return -1;
    world_.resources_.remove(resource);
    world_.carrying_[index_] = 1;
    world_.searching_[index_] = 0;
    return world_.resources_.count_within(x(), y(), world_.scenario_.survey_radius);
  }
  bool deliver() override {
    if (!world_.carrying_[index_] || !at_nest()) return false;
    world_.carrying_[index_] = 0;
    ++world_.delivered_;
    world_.delivery_hash_ = mix_hash(mix_hash(world_.delivery_hash_, static_cast<std::uint64_t>(world_.tick_)),
                                     static_cast<std::uint64_t>(robot_));
    return true;
  }
  void lay_pheromone(double x, double y, double decay_rate) override {
    if (!at_nest()) return;
    world_.pheromones_.lay(x, y, time(), decay_rate);
    ++world_.pheromones_laid_;
  }
  void record_site_fidelity_return() override { ++world_.site_fidelity_returns_; }
  void record_decision(DecisionPoint point, double stimulus, StrategyChoice choice) override {
    ++(choice == StrategyChoice::uniform ? world_.uniform_choices_ : world_.clustered_choices_);
    if (world_.record_decisions_) world_.decisions_.push_back({world_.tick_, robot_, point, stimulus, choice});
  }

 private:
  World& world_;
  int robot_;
  std::size_t index_;
  Events events_;
};

World::World(const Scenario& scenario, const Strategy& strategy, Distribution distribution, std::uint64_t seed)
    : scenario_(scenario),
      controller_(make_controller(strategy, scenario)),
      placement_random_(derive_seed(seed, kPlacementStream)) {
  const auto robots = static_cast<std::size_t>(scenario.robots);
  for (std::size_t i = 0; i < robots; ++i) robot_random_.emplace_back(derive_seed(seed, kRobotStreamBase + i));
  for (auto* array : {&x_, &y_, &heading_, &direction_x_, &direction_y_}) array->assign(robots, 0.0);
  motion_.assign(robots, Motion{});
  for (auto* array : {&carrying_, &searching_, &check_reach_, &reach_event_}) array->assign(robots, 0);
  motion_event_.assign(robots, 1);  // every controller is called once at the start
  event_pending_.assign(robots, 1);
  for (std::size_t i = 0; i < robots; ++i) pending_events_.push_back(i);
  pending_events_.reserve(robots);
  handling_.reserve(robots);
  reach_checks_.reserve(robots);
  timer_tick_.assign(robots, -1);

  step_per_tick_ = scenario.forward_speed / scenario.ticks_per_second;
  turn_per_tick_ = scenario.turn_rate / scenario.ticks_per_second;
  turn_cosine_ = std::cos(turn_per_tick_);
  turn_sine_ = std::sin(turn_per_tick_);
  reachable_limit_ = scenario.half_size() - scenario.robot_radius - scenario.obstacle_range - 0.01;
  stuck_ticks_ = std::max(1, static_cast<int>(std::lround(scenario.stuck_time * scenario.ticks_per_second)));
  const double body = 2 * scenario.robot_radius;
  interaction_reach_ = std::hypot(body + scenario.obstacle_range, body);
  const double interaction = interaction_reach_ + 2 * step_per_tick_;
  robot_index_.configure(scenario.robots, interaction * 1.05);
  coarse_robot_index_.configure(scenario.robots, 3 * interaction * 1.05);
  robot_clear_ticks_.assign(robots, 0);
  wall_clear_ticks_.assign(robots, 0);
  last_blocker_.assign(robots, -1);
  resource_clear_ticks_.assign(robots, 0);
  const double query = std::max({scenario.survey_radius, scenario.pickup_range, scenario.pile_grid,
                                 scenario.resource_spacing});
  resources_.configure(scenario.half_size(), query, scenario.resources);
  resource_far_distance_ = query;
  pheromones_.reserve(static_cast<std::size_t>(scenario.resources) + robots);
  place_start_grid();
  robot_index_.insert_all(x_.data(), y_.data(), scenario.robots);
  coarse_robot_index_.insert_all(x_.data(), y_.data(), scenario.robots);
  place_initial_resources(distribution);
}

World::~World() = default;

void World::place_start_grid() {
  const Scenario& s = scenario_;
  for (int i = 0; i < s.robots; ++i) {
    const int column = i % s.start_columns;
    const int row = i / s.start_columns;
    x_[static_cast<std::size_t>(i)] = (column - (s.start_columns - 1) / 2.0) * s.start_spacing;
    y_[static_cast<std::size_t>(i)] = ((s.start_rows - 1) / 2.0 - row) * s.start_spacing;
    set_heading(i, 0.0);  // all facing +x
  }
}

void World::place_initial_resources(Distribution distribution) {
  switch (distribution) {
    case Distribution::uniform: current_distribution_ = BasicDistribution::uniform; break;
    case Distribution::clustered: current_distribution_ = BasicDistribution::clustered; break;
    case Distribution::powerlaw: current_distribution_ = BasicDistribution::powerlaw; break;
    case Distribution::jumble:
    case Distribution::mystery:
      current_distribution_ = static_cast<BasicDistribution>(placement_random_.below(3));
      break;
  }
  initial_distribution_ = current_distribution_;
  place_resources(resources_, scenario_.resources, current_distribution_, scenario_, placement_random_);
  initial_resources_ = resources_.placed();
  for (int i = 0; i < resources_.placed(); ++i)
    if (resources_.count_within(resources_.x(i), resources_.y(i), scenario_.survey_radius, i) == 0)
      ++initially_isolated_;
  if (distribution == Distribution::jumble)
    next_redistribution_tick_ = std::llround(scenario_.jumble_period * scenario_.ticks_per_second);
}

void World::set_heading(int robot, double heading) {
  const auto i = static_cast<std::size_t>(robot);
  heading_[i] = heading;
  direction_x_[i] = std::cos(heading);
  direction_y_[i] = std::sin(heading);
}

void World::rotate_one_tick(int robot, double sign) {
  // Rotating the direction vector by a fixed angle needs no trigonometry per
  // tick (and no libm, whose last bits may differ between platforms).
  const auto i = static_cast<std::size_t>(robot);
  const double sine = sign * turn_sine_;
  const double x = direction_x_[i], y = direction_y_[i];
  direction_x_[i] = x * turn_cosine_ - y * sine;
  direction_y_[i] = x * sine + y * turn_cosine_;
  heading_[i] = wrap_angle(heading_[i] + sign * turn_per_tick_);
}

bool World::finished() const {
  if (tick_ >= scenario_.total_ticks()) return true;
  if (resources_.remaining() > 0) return false;
  return std::none_of(carrying_.begin(), carrying_.end(), [](std::uint8_t c) { return c != 0; });
}

void World::run_until(std::int64_t tick) {
  while (tick_ < tick && !finished()) step();
}

void World::step() {
  Stopwatch stopwatch(profiling_);
  sense();
  stopwatch.lap(profile_.sense);
  decide();
  stopwatch.lap(profile_.decide);
  move();
  stopwatch.lap(profile_.move);
  decay_pheromones();
  stopwatch.lap(profile_.decay);
  ++tick_;
  run_loop_functions();
  if (trail_seconds_ > 0 && tick_ % scenario_.ticks_per_second == 0) record_trail_sample();
  stopwatch.lap(profile_.loop);
}

void World::sense() {
  for (const std::size_t i : reach_checks_) {
    check_reach_[i] = 0;
    if (!searching_[i] || carrying_[i]) continue;
    // Each check follows at most one drive step, and resources do not move:
    // a robot that was `slack` metres from the nearest one needs that many
    // steps to reach it.
    if (resource_clear_ticks_[i] > 0) {
      --resource_clear_ticks_[i];
      continue;
    }
    double nearest = resource_far_distance_;
    const int found = resources_.find_within(x_[i], y_[i], scenario_.pickup_range, &nearest);
    if (found >= 0) {
      reach_event_[i] = 1;
      raise_event(i);
    }
    const double slack = std::min(nearest, resource_far_distance_) - scenario_.pickup_range - 1e-9;
    if (proximity_shortcuts_)
      resource_clear_ticks_[i] = ticks_within(slack, step_per_tick_);
  }
  reach_checks_.clear();
}

void World::request_reach_check(std::size_t robot) {
  if (check_reach_[robot]) return;
  check_reach_[robot] = 1;
  reach_checks_.push_back(robot);
}

void World::raise_event(std::size_t robot) {
  if (event_pending_[robot]) return;
  event_pending_[robot] = 1;
  pending_events_.push_back(robot);
}

void World::signal_motion_done(std::size_t robot) {
  motion_event_[robot] = 1;
  raise_event(robot);
}

void World::collect_due_timers() {
  if (tick_ < earliest_timer_tick_) return;
  earliest_timer_tick_ = INT64_MAX;
  for (std::size_t i = 0; i < timer_tick_.size(); ++i) {
    if (timer_tick_[i] < 0) continue;
    if (timer_tick_[i] <= tick_)
      raise_event(i);
    else
      earliest_timer_tick_ = std::min(earliest_timer_tick_, timer_tick_[i]);
  }
}


void World::decide() {
  collect_due_timers();
  // Robots are handled in index order whatever order their events came in.
  std::sort(pending_events_.begin(), pending_events_.end());
  handling_.swap(pending_events_);
  pending_events_.clear();
  for (const std::size_t i : handling_) {
    event_pending_[i] = 0;
    const bool timer = timer_tick_[i] >= 0 && tick_ >= timer_tick_[i];
    if (timer) timer_tick_[i] = -1;  // one shot; the controller sets it again
    const Io::Events events{motion_event_[i] != 0, reach_event_[i] != 0, timer};
    // Cleared before the call: an event the call itself raises (a goal
    // already reached) is handled next tick, not lost.
    motion_event_[i] = 0;
    reach_event_[i] = 0;
    Io io(*this, static_cast<int>(i), events);
    controller_->handle(static_cast<int>(i), io);
  }
  handling_.clear();
}

void World::move() {
  for (int robot = 0; robot < scenario_.robots; ++robot) {
    auto& clear = robot_clear_ticks_[static_cast<std::size_t>(robot)];
    if (clear > 0) --clear;
    advance_motion(robot);
  }
}

void World::decay_pheromones() { pheromones_.remove_expired(time()); }

void World::run_loop_functions() {
  if (next_redistribution_tick_ < 0 || tick_ < next_redistribution_tick_) return;
  // Jumble: re-place every uncollected resource (not the carried ones) by a
  // freshly drawn basic distribution.
  next_redistribution_tick_ += std::llround(scenario_.jumble_period * scenario_.ticks_per_second);
  const int uncollected = resources_.remaining();
  current_distribution_ = static_cast<BasicDistribution>(placement_random_.below(3));
  resources_.clear();
  place_resources(resources_, uncollected, current_distribution_, scenario_, placement_random_);
  ++redistributions_;
  for (std::size_t i = 0; i < x_.size(); ++i) request_reach_check(i);
  std::fill(resource_clear_ticks_.begin(), resource_clear_ticks_.end(), 0);
}

void World::plan_travel(int robot) {
  const auto i = static_cast<std::size_t>(robot);
  Motion& motion = motion_[i];
  const double dx = motion.goal_x - x_[i];
  const double dy = motion.goal_y - y_[i];
  const double distance = std::sqrt(dx * dx + dy * dy);
  motion.drive_left = distance - motion.arrival_radius;
  if (motion.drive_left <= 0) {
    motion.phase = MotionPhase::done;
    signal_motion_done(i);
    return;
  }
  turn_then_drive(robot, std::atan2(dy, dx));
}

void World::turn_then_drive(int robot, double heading) {
  const auto i = static_cast<std::size_t>(robot);
  Motion& motion = motion_[i];
  motion.target_heading = heading;
  motion.turn_ticks_left = static_cast<int>(std::ceil(std::abs(wrap_angle(heading - heading_[i])) / turn_per_tick_));
  motion.phase = MotionPhase::turning;
  if (motion.turn_ticks_left == 0) {
    set_heading(robot, heading);
    motion.phase = MotionPhase::driving;
  }
}

bool World::clear_of_robots(int robot, double x, double y) const {
  if (robot_clear_ticks_[static_cast<std::size_t>(robot)] > 0) return true;
  const double minimum = 2 * scenario_.robot_radius;
  bool free = true;
  robot_index_.visit_near(x, y, [&](int other) {
    if (other == robot) return;
    const double dx = x_[static_cast<std::size_t>(other)] - x;
    const double dy = y_[static_cast<std::size_t>(other)] - y;
    if (dx * dx + dy * dy < minimum * minimum) free = false;
  });
  return free;
}

ObstacleReading World::sense_obstacles(int robot) {
  const auto i = static_cast<std::size_t>(robot);
  const double x = x_[i], y = y_[i], ux = direction_x_[i], uy = direction_y_[i];
  ObstacleReading reading;
  if (robot_clear_ticks_[i] == 0) {
    const double body = 2 * scenario_.robot_radius;
    const double reach = body + scenario_.obstacle_range;
    double nearest_along = reach;
    double closest_squared = std::numeric_limits<double>::infinity();
    // Another robot blocks if it lies in the corridor the body would sweep
    // over the sensing range ahead.
    const auto look = [&](int other) {
      if (other == robot) return;
      const double dx = x_[static_cast<std::size_t>(other)] - x;
      const double dy = y_[static_cast<std::size_t>(other)] - y;
      const double distance_squared = dx * dx + dy * dy;
      if (distance_squared < closest_squared) {
        closest_squared = distance_squared;
        reading.neighbour_dx = dx;
        reading.neighbour_dy = dy;
      }
      const double along = dx * ux + dy * uy;
      if (along <= 0 || along >= nearest_along) return;
      const double lateral = ux * dy - uy * dx;
      if (std::abs(lateral) >= body) return;
      nearest_along = along;
      reading.blocked = true;
      reading.blocker = other;
      reading.turn_sign = lateral > 0 ? -1.0 : 1.0;  // obstacle on the left: turn right
    };
    robot_index_.visit_near(x, y, look);
    reading.neighbour_seen = closest_squared <= reach * reach;
    last_blocker_[i] = reading.blocker;
    if (reading.blocked) return reading;
    if (proximity_shortcuts_) remember_robot_clearance(robot, closest_squared);
  }
  const double wall = scenario_.half_size() - scenario_.robot_radius;
  // Whatever its heading, a robot this far from every wall cannot sense one
  // for this many drive steps.
  const double wall_slack = wall - std::max(std::abs(x), std::abs(y)) - scenario_.obstacle_range - 1e-9;
  wall_clear_ticks_[i] = ticks_within(wall_slack, step_per_tick_);
  const double ahead_x = x + ux * scenario_.obstacle_range;
  const double ahead_y = y + uy * scenario_.obstacle_range;
  if (std::abs(ahead_x) > wall || std::abs(ahead_y) > wall) {
    // Turn the short way round to run along the wall.
    const double normal_x = std::abs(ahead_x) > wall ? (ahead_x > 0 ? 1.0 : -1.0) : 0.0;
    const double normal_y = std::abs(ahead_y) > wall ? (ahead_y > 0 ? 1.0 : -1.0) : 0.0;
    reading.turn_sign = (ux * normal_y - uy * normal_x) > 0 ? -1.0 : 1.0;
    reading.blocked = true;
  }
  return reading;
}

bool World::still_blocked(int robot) const {
  // A jammed robot turning in place is usually blocked by the same robot as a
  // tick ago; if that one is still in the corridor the full look would say
  // "blocked" too, so it is not needed.
  const auto i = static_cast<std::size_t>(robot);
  const int other = last_blocker_[i];
  if (other < 0) return false;
  const double dx = x_[static_cast<std::size_t>(other)] - x_[i];
  const double dy = y_[static_cast<std::size_t>(other)] - y_[i];
  const double along = dx * direction_x_[i] + dy * direction_y_[i];
  const double lateral = direction_x_[i] * dy - direction_y_[i] * dx;
  const double body = 2 * scenario_.robot_radius;
  return along > 0 && along < body + scenario_.obstacle_range && std::abs(lateral) < body;
}

void World::remember_robot_clearance(int robot, double closest_squared) {
  const auto i = static_cast<std::size_t>(robot);
  const double x = x_[i], y = y_[i];
  // The fine scan proved nothing within one fine cell; the coarse index (cells
  // three times as wide) finds every robot within one coarse cell.
  const double fine_bound = robot_index_.cell_size() - 2 * step_per_tick_;
  if (closest_squared < fine_bound * fine_bound) {
    robot_clear_ticks_[i] = 0;
    return;
  }
  coarse_robot_index_.visit_near(x, y, [&](int other) {
    if (other == robot) return;
    const double dx = x_[static_cast<std::size_t>(other)] - x;
    const double dy = y_[static_cast<std::size_t>(other)] - y;
    closest_squared = std::min(closest_squared, dx * dx + dy * dy);
  });
  const double closest = std::min(std::sqrt(closest_squared), coarse_robot_index_.cell_size());
  // Two robots close in by at most two drive steps a tick: until the gap can
  // have shrunk to the interaction distance (the corridor's far corners),
  // skip looking. Exact, not an approximation: nothing can be sensed or
  // touched in that time.
  const double slack = closest - interaction_reach_ - 1e-9;
  robot_clear_ticks_[i] = ticks_within(slack, 2 * step_per_tick_);
}

bool World::drive(int robot, double distance, bool corridor_clear) {
  const auto i = static_cast<std::size_t>(robot);
  const double x = x_[i] + direction_x_[i] * distance;
  const double y = y_[i] + direction_y_[i] * distance;
  const double wall = scenario_.half_size() - scenario_.robot_radius;
  if (std::abs(x) > wall || std::abs(y) > wall) return false;
  // A clear corridor (body width, sensing range ahead) already proves that a
  // step shorter than the range cannot touch another robot.
  const bool proven = corridor_clear && distance <= scenario_.obstacle_range;
  if (!proven && !clear_of_robots(robot, x, y)) return false;
  place(robot, x, y, distance);
  return true;
}

void World::move_forward(int robot, double distance) {
  const auto i = static_cast<std::size_t>(robot);
  place(robot, x_[i] + direction_x_[i] * distance, y_[i] + direction_y_[i] * distance, distance);
}

void World::place(int robot, double x, double y, double distance) {
  const auto i = static_cast<std::size_t>(robot);
  x_[i] = x;
  y_[i] = y;
  robot_index_.update(robot, x, y);
  coarse_robot_index_.update(robot, x, y);
  distance_driven_ += distance;
  if (wall_clear_ticks_[i] > 0) --wall_clear_ticks_[i];  // every step uses up the wall margin
  if (searching_[i]) request_reach_check(i);
}

void World::start_retreat(int robot, const ObstacleReading& reading) {
  const auto i = static_cast<std::size_t>(robot);
  Motion& motion = motion_[i];
  // Back away from the nearest robot; pinned by a wall only, turn round.
  const double heading = reading.neighbour_seen ? std::atan2(-reading.neighbour_dy, -reading.neighbour_dx)
                                                : wrap_angle(heading_[i] + kPi);
  motion.target_heading = heading;
  motion.turn_ticks_left = static_cast<int>(std::ceil(std::abs(wrap_angle(heading - heading_[i])) / turn_per_tick_));
  motion.phase = MotionPhase::retreat_turning;
  motion.blocked_ticks = 0;
}

void World::finish_manoeuvre(int robot) {
  Motion& motion = motion_[static_cast<std::size_t>(robot)];
  motion.blocked_ticks = 0;
  if (motion.kind == MotionKind::travel) {
    plan_travel(robot);  // heads for its goal again
  } else {
    motion.phase = MotionPhase::done;  // a search step ends with the manoeuvre
    signal_motion_done(static_cast<std::size_t>(robot));
  }
}

void World::advance_motion(int robot) {
  const auto i = static_cast<std::size_t>(robot);
  Motion& motion = motion_[i];
  switch (motion.phase) {
    case MotionPhase::done:
      return;
    case MotionPhase::turning:
      if (--motion.turn_ticks_left > 0) return;
      set_heading(robot, motion.target_heading);
      if (motion.kind == MotionKind::turn) {
        motion.phase = MotionPhase::done;
        signal_motion_done(i);
      } else {
        motion.phase = MotionPhase::driving;
      }
      return;
    case MotionPhase::driving: {
      const double distance = std::min(step_per_tick_, motion.drive_left);
      if (robot_clear_ticks_[i] > 0 && wall_clear_ticks_[i] > 0) {
        move_forward(robot, distance);  // proven alone and away from the walls: nothing to sense
      } else {
        const ObstacleReading reading = sense_obstacles(robot);
        if (reading.blocked || !drive(robot, distance, true)) {
          ++collisions_;
          motion.phase = MotionPhase::avoid_turning;
          motion.avoid_turn_sign = reading.turn_sign;
          return;
        }
      }
      motion.blocked_ticks = 0;
      motion.drive_left -= distance;
      if (motion.drive_left <= 1e-9) {
        motion.phase = MotionPhase::done;
        signal_motion_done(i);
      }
      return;
    }
    case MotionPhase::avoid_turning: {
      rotate_one_tick(robot, motion.avoid_turn_sign);
      if (proximity_shortcuts_ && still_blocked(robot)) {
        if (++motion.blocked_ticks >= stuck_ticks_) start_retreat(robot, sense_obstacles(robot));
        return;
      }
      const ObstacleReading reading = sense_obstacles(robot);
      if (!reading.blocked) {
        motion.phase = MotionPhase::avoid_driving;
        motion.drive_left = scenario_.avoidance_step;
      } else if (++motion.blocked_ticks >= stuck_ticks_) {
        start_retreat(robot, reading);
      }
      return;
    }
    case MotionPhase::avoid_driving: {
      const double distance = std::min(step_per_tick_, motion.drive_left);
      const bool blocked = (proximity_shortcuts_ && still_blocked(robot)) || sense_obstacles(robot).blocked;
      if (blocked || !drive(robot, distance, true)) {
        motion.phase = MotionPhase::avoid_turning;  // same manoeuvre, keep turning the same way
        ++motion.blocked_ticks;
        return;
      }
      motion.drive_left -= distance;
      if (motion.drive_left <= 1e-9) finish_manoeuvre(robot);
      return;
    }
    case MotionPhase::retreat_turning:
      if (motion.turn_ticks_left-- > 0) return;
      set_heading(robot, motion.target_heading);
      motion.phase = MotionPhase::retreat_driving;
      motion.drive_left = scenario_.retreat_distance;
      return;
    case MotionPhase::retreat_driving: {
      // Backing off ignores the sensing margin; only bodies and walls stop it.
      const double distance = std::min(step_per_tick_, motion.drive_left);
      if (distance > 0 && drive(robot, distance, false) && (motion.drive_left -= distance) > 1e-9) return;
      motion.phase = MotionPhase::waiting;
      motion.wait_ticks = static_cast<int>(robot_random_[i].below(static_cast<std::uint64_t>(stuck_ticks_) + 1));
      return;
    }
    case MotionPhase::waiting:
      if (motion.wait_ticks-- > 0) return;
      finish_manoeuvre(robot);
      return;
  }
}

RunResult World::result() const {
  RunResult result;
  result.resources_delivered = delivered_;
  const double minutes = time() / 60.0;
  result.deliveries_per_minute = minutes > 0 ? delivered_ / minutes : 0.0;
  result.collisions = collisions_;
  result.pheromones_laid = pheromones_laid_;
  result.site_fidelity_returns = site_fidelity_returns_;
  result.distance_driven = distance_driven_;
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
