#pragma once
// The CPFA state machine (SPEC section 4), and ADMA (SPEC section 6), which is
// the same machine switching between two parameter sets by response
// thresholds. A plain CPFA swarm is an ADMA with one strategy and no switching.
#include <cstdint>
#include <vector>

#include "sim/controller.hpp"
#include "sim/strategy.hpp"

namespace forage::sim {

// sigma_t = omega + (4 pi - omega) exp(-lambda_id t): the turning SD of
// informed search step t.
double informed_search_sigma(double omega, double rate_of_informed_search_decay, int step);
// Response threshold: P = s^2 / (s^2 + theta^2) (0 when s = theta = 0).
double response_probability(double stimulus, double threshold);

class CpfaController : public Controller {
 public:
  // `departure_check`: seconds between p_s draws while travelling uninformed.
  CpfaController(const CpfaParameters& parameters, int robots, double departure_check);  // CPFA
  CpfaController(const AdmaSettings& settings, int robots, double departure_check);      // ADMA
  void handle(int robot, RobotIo& io) override;

  StrategyChoice strategy_of(int robot) const { return robots_[static_cast<std::size_t>(robot)].strategy; }

 private:
  enum class State : std::uint8_t { start, departing_uninformed, departing_informed, searching, surveying, returning };
  struct Robot {
    State state = State::start;
    StrategyChoice strategy = StrategyChoice::uniform;
    bool informed = false;     // the current search is informed
    int search_steps = 0;      // steps since the informed search began
    bool has_site = false;
    double site_x = 0.0;
    double site_y = 0.0;
    int sensed = 0;            // k = n + 1 at the last pickup
  };

  const CpfaParameters& parameters(const Robot& robot) const;
  void depart_uninformed(Robot& robot, RobotIo& io);
  void depart_informed(Robot& robot, RobotIo& io, double x, double y);
  void begin_search(Robot& robot, RobotIo& io, bool informed);
  void take_search_step(Robot& robot, RobotIo& io);
  void return_to_nest(Robot& robot, RobotIo& io);
  void pick_up(Robot& robot, RobotIo& io);
  void decide_at_nest(Robot& robot, RobotIo& io);

  CpfaParameters uniform_;
  CpfaParameters clustered_;
  bool adaptive_;  // ADMA: switch strategies at the decision points
  double departure_check_;
  double pickup_threshold_ = 1.0;
  double nest_threshold_ = 1.0;
  std::vector<Robot> robots_;
};

}  // namespace forage::sim
