#include "sim/cpfa_controller.hpp"

#include <cmath>
#include <numbers>

namespace forage::sim {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kFourPi = 4.0 * kPi;
// CPFA-ARGoS's survey heads for absolute headings k x 3.14 / 2, k = 0..4.
constexpr double kSurveyQuarterTurn = 3.14 / 2;

Activity activity_of_state(int state) {
  constexpr Activity kActivities[] = {Activity::departing, Activity::searching, Activity::surveying,
                                      Activity::returning};
  return kActivities[state];
}

}  // namespace

CpfaController::SurveyHeadings CpfaController::survey_headings() {
  SurveyHeadings headings;
  for (std::size_t k = 0; k < headings.size(); ++k) {
    const double angle = signed_normalize(static_cast<int>(k) * kSurveyQuarterTurn);
    headings[k] = {angle, std::cos(angle), std::sin(angle)};
  }
  return headings;
}

double informed_search_sigma(double omega, double rate_of_informed_search_decay, int step) {
  return omega + (kFourPi - omega) * std::exp(-rate_of_informed_search_decay * step);
}

double response_probability(double stimulus, double threshold) {
  const double s2 = stimulus * stimulus;
  const double denominator = s2 + threshold * threshold;
  return denominator > 0 ? s2 / denominator : 0.0;
}

double reading_probability(AdmaResponse response, double exponent, double stimulus, double threshold, double count) {
  if (response == AdmaResponse::gate) return stimulus > count ? threshold : 0.0;
  if (exponent == 2.0) return response_probability(stimulus, threshold);  // today's arithmetic, bit for bit
  const double s = std::pow(stimulus, exponent);
  const double denominator = s + std::pow(threshold, exponent);
  return denominator > 0 ? s / denominator : 0.0;
}

CpfaController::CpfaController(const CpfaParameters& parameters, int robots, const CpfaSettings& settings)
    : uniform_(parameters),
      clustered_(parameters),
      adaptive_(false),
      settings_(settings),
      navigation_(settings.navigation),
      survey_headings_(survey_headings()),
      robots_(static_cast<std::size_t>(robots)) {}

CpfaController::CpfaController(const AdmaSettings& adma, int robots, const CpfaSettings& settings)
    : uniform_(adma.uniform_strategy),
      clustered_(adma.clustered_strategy),
      adaptive_(true),
      adma_(adma),
      settings_(settings),
      navigation_(settings.navigation),
      survey_headings_(survey_headings()),
      robots_(static_cast<std::size_t>(robots)) {}

const CpfaParameters& CpfaController::parameters(const Robot& robot) const {
  return robot.strategy == StrategyChoice::clustered ? clustered_ : uniform_;
}

void CpfaController::step(int index, RobotIo& io) {
  Robot& robot = robots_[static_cast<std::size_t>(index)];
  switch (robot.state) {
    case State::departing: depart(robot, io); break;
    case State::searching:
      if (decision_tick(io)) search(robot, io);
      break;
    case State::surveying: survey(robot, io); break;
    case State::returning: go_home(robot, io); break;
  }
  io.show(activity_of_state(static_cast<int>(robot.state)));
  navigation_.step(robot.navigator, io);
}

// Every robot starts here with the nest centre as its target, so it first
// drives there and only then picks a wall to head for (CPFA-ARGoS's start).
void CpfaController::depart(Robot& robot, RobotIo& io) {
  const bool decision = decision_tick(io);
  if (!robot.informed && !decision) return;
  const bool arrived = navigation_.at_target(robot.navigator, io);
  if (decision && !robot.informed) {
    const bool heading_for_nest = robot.navigator.target_x == 0.0 && robot.navigator.target_y == 0.0;
    if (!heading_for_nest && io.random().uniform() < parameters(robot).probability_of_switching_to_search) {
      navigation_.stop(robot.navigator);
      robot.state = State::searching;
      robot.search_steps = 0;
      set_search_target(robot, io, io.random().normal(0.0, parameters(robot).uninformed_search_variation));
    } else if (arrived) {
      set_random_wall_target(robot, io);
    }
  }
  if (robot.informed && arrived) {
    robot.state = State::searching;
    robot.search_steps = 0;
  }
}

void CpfaController::search(Robot& robot, RobotIo& io) {
  if (!io.carrying()) {
    const int others = io.pick_up();
    if (others >= 0) pick_up(robot, io, others);
  }
  if (io.carrying()) return;
  // CPFA-ARGoS compares the squared distance with the arrival tolerance here:
  // an uninformed search step ends within sqrt(0.05) = 0.22 m of its target.
  const double dx = io.x() - robot.navigator.target_x;
  const double dy = io.y() - robot.navigator.target_y;
  if (dx * dx + dy * dy >= settings_.navigation.arrival_tolerance) return;
  const CpfaParameters& p = parameters(robot);
  if (io.random().uniform() < p.probability_of_returning_to_nest) {
    robot.remembers_site = false;  // gives up and forgets its site
    navigation_.set_target(robot.navigator, io, 0.0, 0.0);
    robot.state = State::returning;
    return;
  }
  if (!robot.informed) {
    set_search_target(robot, io, io.random().normal(0.0, p.uninformed_search_variation));
  } else if (navigation_.at_target(robot.navigator, io)) {
    const double sigma =
        informed_search_sigma(p.uninformed_search_variation, p.rate_of_informed_search_decay, robot.search_steps++);
    set_search_target(robot, io, io.random().normal(0.0, sigma));
  }
}

void CpfaController::pick_up(Robot& robot, RobotIo& io, int others) {
  if (adaptive_) {
    // Decision point 1: resources left near the pickup suggest a cluster.
    const int stimulus = adma_.pickup_radius > 0.0 ? io.resources_near(adma_.pickup_radius) : others;
    const bool clustered = io.random().uniform() < reading_probability(adma_.response, adma_.response_exponent, stimulus,
                                                                       adma_.pickup_threshold, adma_.pickup_count);
    robot.strategy = clustered ? StrategyChoice::clustered : StrategyChoice::uniform;
    io.record_decision(DecisionPoint::pickup, stimulus, robot.strategy);
  }
  robot.state = State::surveying;
  robot.sensed = others + 1;
  robot.site_x = io.x();
  robot.site_y = io.y();
  robot.remembers_site = true;
  navigation_.set_target(robot.navigator, io, 0.0, 0.0);
}

// The survey turns the robot to five absolute headings in turn, each target a
// search step away along it; a heading counts once the robot faces it.
void CpfaController::survey(Robot& robot, RobotIo& io) {
  if (robot.survey_turns >= kSurveyHeadings) {
    robot.survey_turns = 0;
    robot.state = State::returning;
    navigation_.set_target(robot.navigator, io, 0.0, 0.0);
    return;
  }
  const SurveyHeading& heading = survey_headings_[static_cast<std::size_t>(robot.survey_turns)];
  const double step = settings_.navigation.search_step;
  navigation_.set_target(robot.navigator, io, io.x() + step * heading.cos, io.y() + step * heading.sin);
  if (std::abs(signed_normalize(io.heading() - heading.angle)) < settings_.navigation.heading_tolerance)
    ++robot.survey_turns;
}

void CpfaController::go_home(Robot& robot, RobotIo& io) {
  if (!io.at_nest()) {
    navigation_.set_target(robot.navigator, io, 0.0, 0.0);
    return;
  }
  decide_at_nest(robot, io);
}

// The trails the nest reports: every active one, or those laid within the
// reading's window (a pheromone's laid time is part of what the nest holds).
int CpfaController::nest_stimulus(const PheromoneBoard& board, RobotIo& io) const {
  if (adma_.nest_window <= 0.0) return board.active();
  const double since = static_cast<double>(io.tick()) / io.ticks_per_second() - adma_.nest_window;
  int recent = 0;
  for (const Pheromone& pheromone : board.pheromones()) recent += pheromone.laid_time >= since;
  return recent;
}

void CpfaController::decide_at_nest(Robot& robot, RobotIo& io) {
  const PheromoneBoard& board = io.nest_pheromones();
  const bool decides = robot.strategy == StrategyChoice::uniform || adma_.nest_returns_to_uniform;
  if (adaptive_ && decides) {
    // Decision point 2: many trails suggest clustered resources. In today's
    // reading only a robot on CPFA_u draws (CPFA_c keeps CPFA_c).
    const int trails = nest_stimulus(board, io);
    const bool clustered = io.random().uniform() < reading_probability(adma_.response, adma_.response_exponent, trails,
                                                                       adma_.nest_threshold, adma_.nest_count);
    robot.strategy = clustered ? StrategyChoice::clustered : StrategyChoice::uniform;
    io.record_decision(DecisionPoint::nest, trails, robot.strategy);
  } else if (adaptive_) {
    io.record_decision(DecisionPoint::nest, nest_stimulus(board, io), robot.strategy);  // CPFA_c keeps CPFA_c
  }
  const CpfaParameters& p = parameters(robot);
  const double lay_probability = poisson_cdf(robot.sensed, p.rate_of_laying_pheromone);
  const double return_probability = poisson_cdf(robot.sensed, p.rate_of_site_fidelity);
  const double lay_draw = io.random().uniform();
  const double return_draw = io.random().uniform();
  if (io.carrying() && io.deliver() && robot.remembers_site && lay_draw < lay_probability) {
    // Laid with the time in whole seconds, as CPFA-ARGoS stamps it.
    const double laid_time = static_cast<double>(io.tick() / io.ticks_per_second());
    io.lay_pheromone(robot.site_x, robot.site_y, laid_time, p.rate_of_pheromone_decay);
  }
  robot.state = State::departing;
  if (robot.remembers_site && return_draw < return_probability) {
    io.record_site_fidelity_return();
    robot.informed = true;
    navigation_.set_target(robot.navigator, io, robot.site_x, robot.site_y);
    return;
  }
  const int trail = board.pick(io.tick() / static_cast<double>(io.ticks_per_second()), io.random());
  if (trail >= 0) {
    const Pheromone& pheromone = board.pheromones()[static_cast<std::size_t>(trail)];
    robot.informed = true;
    navigation_.set_target(robot.navigator, io, pheromone.x, pheromone.y);
    return;
  }
  robot.informed = false;
  set_random_wall_target(robot, io);
}

void CpfaController::set_search_target(Robot& robot, RobotIo& io, double turn) {
  const double heading = io.heading() + turn;
  const double step = settings_.navigation.search_step;
  navigation_.set_target(robot.navigator, io, io.x() + step * std::cos(heading), io.y() + step * std::sin(heading));
}

// A wall drawn uniformly, then a uniform point on it, inside the target limit.
void CpfaController::set_random_wall_target(Robot& robot, RobotIo& io) {
  const double limit = settings_.navigation.target_limit;
  const double wall = io.random().uniform();
  const double along = io.random().uniform(-limit, limit);
  double x = along, y = limit;  // north
  if (wall >= 0.75) {
    x = -limit, y = along;  // west
  } else if (wall >= 0.5) {
    x = limit, y = along;  // east
  } else if (wall >= 0.25) {
    y = -limit;  // south
  }
  navigation_.set_target(robot.navigator, io, x, y);
}

}  // namespace forage::sim
