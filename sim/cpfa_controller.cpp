#include "sim/cpfa_controller.hpp"

#include <cmath>
#include <numbers>

namespace forage::sim {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kFourPi = 4.0 * std::numbers::pi;
}  // namespace

double informed_search_sigma(double omega, double rate_of_informed_search_decay, int step) {
  return omega + (kFourPi - omega) * std::exp(-rate_of_informed_search_decay * step);
}

double response_probability(double stimulus, double threshold) {
  const double s2 = stimulus * stimulus;
  const double denominator = s2 + threshold * threshold;
  return denominator > 0 ? s2 / denominator : 0.0;
}

CpfaController::CpfaController(const CpfaParameters& parameters, int robots, double departure_check)
    : uniform_(parameters),
      clustered_(parameters),
      adaptive_(false),
      departure_check_(departure_check),
      robots_(static_cast<std::size_t>(robots)) {}

CpfaController::CpfaController(const AdmaSettings& settings, int robots, double departure_check)
    : uniform_(settings.uniform_strategy),
      clustered_(settings.clustered_strategy),
      adaptive_(true),
      departure_check_(departure_check),
      pickup_threshold_(settings.pickup_threshold),
      nest_threshold_(settings.nest_threshold),
      robots_(static_cast<std::size_t>(robots)) {}

const CpfaParameters& CpfaController::parameters(const Robot& robot) const {
  return robot.strategy == StrategyChoice::clustered ? clustered_ : uniform_;
}

void CpfaController::handle(int index, RobotIo& io) {
  Robot& robot = robots_[static_cast<std::size_t>(index)];
  switch (robot.state) {
    case State::start:
      depart_uninformed(robot, io);
      break;
    case State::departing_uninformed:
      if (io.motion_done()) {
        begin_search(robot, io, false);
      } else if (io.timer_fired()) {
        if (io.random().bernoulli(parameters(robot).probability_of_switching_to_search))
          begin_search(robot, io, false);
        else
          io.set_timer(departure_check_);
      }
      break;
    case State::departing_informed:
      if (io.motion_done()) begin_search(robot, io, true);
      break;
    case State::searching:
      if (io.resource_in_reach()) {
        pick_up(robot, io);
      } else if (io.motion_done()) {
        if (io.random().bernoulli(parameters(robot).probability_of_returning_to_nest)) {
          robot.has_site = false;  // gives up and forgets its site
          return_to_nest(robot, io);
        } else {
          take_search_step(robot, io);
        }
      }
      break;
    case State::surveying:
      if (io.motion_done()) return_to_nest(robot, io);
      break;
    case State::returning:
      if (io.motion_done()) decide_at_nest(robot, io);
      break;
  }
}

void CpfaController::depart_uninformed(Robot& robot, RobotIo& io) {
  // A wall drawn uniformly, then a uniform point on it.
  const double half = io.arena_half_size();
  const double along = io.random().uniform(-half, half);
  double x = 0.0, y = 0.0;
  switch (io.random().below(4)) {
    case 0: x = half, y = along; break;
    case 1: x = -half, y = along; break;
    case 2: x = along, y = half; break;
    default: x = along, y = -half; break;
  }
  robot.state = State::departing_uninformed;
  io.set_searching(false);
  io.travel_to(x, y, 0.0);
  io.set_timer(departure_check_);
}

void CpfaController::depart_informed(Robot& robot, RobotIo& io, double x, double y) {
  robot.state = State::departing_informed;
  io.set_searching(false);
  io.travel_to(x, y, 0.0);
}

void CpfaController::begin_search(Robot& robot, RobotIo& io, bool informed) {
  robot.state = State::searching;
  robot.informed = informed;
  robot.search_steps = 0;
  io.set_timer(-1.0);
  io.set_searching(true);
  take_search_step(robot, io);
}

void CpfaController::take_search_step(Robot& robot, RobotIo& io) {
  const CpfaParameters& p = parameters(robot);
  const double sigma = robot.informed ? informed_search_sigma(p.uninformed_search_variation,
                                                              p.rate_of_informed_search_decay, robot.search_steps)
                                      : p.uninformed_search_variation;
  ++robot.search_steps;
  io.search_step(io.heading() + io.random().normal(0.0, sigma));
}

void CpfaController::return_to_nest(Robot& robot, RobotIo& io) {
  robot.state = State::returning;
  io.set_searching(false);
  io.travel_to_nest();
}

void CpfaController::pick_up(Robot& robot, RobotIo& io) {
  const int others = io.pick_up();
  if (others < 0) return;  // another robot took it this tick
  if (adaptive_) {
    // Decision point 1: resources left near the pickup suggest a cluster.
    const bool clustered = io.random().uniform() < response_probability(others, pickup_threshold_);
    robot.strategy = clustered ? StrategyChoice::clustered : StrategyChoice::uniform;
    io.record_decision(DecisionPoint::pickup, others, robot.strategy);
  }
  robot.has_site = true;
  robot.site_x = io.x();
  robot.site_y = io.y();
  robot.sensed = others + 1;
  robot.state = State::surveying;
  io.set_searching(false);
  io.turn_in_place(kTwoPi);
}

void CpfaController::decide_at_nest(Robot& robot, RobotIo& io) {
  const bool delivered = io.carrying() && io.deliver();
  const PheromoneBoard& board = io.nest_pheromones();
  if (adaptive_ && robot.strategy == StrategyChoice::uniform) {
    // Decision point 2: many active trails suggest clustered resources.
    const int trails = board.active();
    const bool clustered = io.random().uniform() < response_probability(trails, nest_threshold_);
    if (clustered) robot.strategy = StrategyChoice::clustered;
    io.record_decision(DecisionPoint::nest, trails, robot.strategy);
  } else if (adaptive_) {
    io.record_decision(DecisionPoint::nest, board.active(), robot.strategy);  // CPFA_c keeps CPFA_c
  }
  const CpfaParameters& p = parameters(robot);
  if (delivered && robot.has_site &&
      io.random().uniform() < poisson_cdf(robot.sensed, p.rate_of_laying_pheromone))
    io.lay_pheromone(robot.site_x, robot.site_y, p.rate_of_pheromone_decay);
  if (delivered && robot.has_site && io.random().uniform() < poisson_cdf(robot.sensed, p.rate_of_site_fidelity)) {
    io.record_site_fidelity_return();
    depart_informed(robot, io, robot.site_x, robot.site_y);
    return;
  }
  const int trail = board.pick(io.time(), io.random());
  if (trail >= 0) {
    const Pheromone& pheromone = board.pheromones()[static_cast<std::size_t>(trail)];
    depart_informed(robot, io, pheromone.x, pheromone.y);
    return;
  }
  depart_uninformed(robot, io);
}

}  // namespace forage::sim
