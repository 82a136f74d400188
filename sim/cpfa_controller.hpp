#pragma once
// The CPFA state machine as CPFA-ARGoS runs it (docs/model.md, "CPFA"), and
// ADMA, which is the same machine switching between two parameter sets by
// response thresholds. A plain CPFA swarm is an ADMA with one strategy and no
// switching.
//
// Stepped every tick for every robot: departing and returning are checked
// every tick, searching once per decision period (half a second), as in
// CPFA-ARGoS; then the robot's navigation moves it towards its target.
#include <array>
#include <cstdint>
#include <vector>

#include "sim/controller.hpp"
#include "sim/navigation.hpp"
#include "sim/strategy.hpp"

namespace forage::sim {

// sigma_t = omega + (4 pi - omega) exp(-lambda_id t): the turning SD of
// informed search step t.
double informed_search_sigma(double omega, double rate_of_informed_search_decay, int step);
// Response threshold: P = s^2 / (s^2 + theta^2) (0 when s = theta = 0).
double response_probability(double stimulus, double threshold);
// The probability of taking CPFA_c under an ADMA reading (docs/model.md
// section 6, "Readings"): hill s^n / (s^n + theta^n) (0 when s = theta = 0;
// n = 2 is response_probability), or gate: theta when s > count, else 0.
double reading_probability(AdmaResponse response, double exponent, double stimulus, double threshold, double count);

struct CpfaSettings {
  NavigationSettings navigation;
  int decision_ticks = 8;       // ticks between searching decisions and p_s draws
};

class CpfaController {
 public:
  static constexpr int kSurveyHeadings = 5;

  CpfaController(const CpfaParameters& parameters, int robots, const CpfaSettings& settings);  // CPFA
  CpfaController(const AdmaSettings& adma, int robots, const CpfaSettings& settings);          // ADMA
  void step(int robot, RobotIo& io);

  StrategyChoice strategy_of(int robot) const { return robots_[static_cast<std::size_t>(robot)].strategy; }

 private:
  enum class State : std::uint8_t { departing, searching, surveying, returning };
  struct Robot {
    Navigator navigator;
    State state = State::departing;
    StrategyChoice strategy = StrategyChoice::uniform;
    bool informed = false;         // heading for, or searching around, a remembered site or a pheromone
    bool remembers_site = false;   // found a resource since it last gave up (CPFA-ARGoS's updateFidelity)
    int search_steps = 0;          // informed search steps taken
    int survey_turns = 0;          // headings of the survey reached so far
    int sensed = 0;                // k = n + 1 at the last pickup
    double site_x = 0.0;
    double site_y = 0.0;
  };

  const CpfaParameters& parameters(const Robot& robot) const;
  // Whether this tick is a decision tick, worked out at the first robot's step of the tick (a division, not
  // one for each robot).
  bool decision_tick(const RobotIo& io) {
    if (io.tick() != decision_checked_tick_) {
      decision_checked_tick_ = io.tick();
      is_decision_tick_ = io.tick() % settings_.decision_ticks == 0;
    }
    return is_decision_tick_;
  }
  void depart(Robot& robot, RobotIo& io);
  void search(Robot& robot, RobotIo& io);
  void survey(Robot& robot, RobotIo& io);
  void go_home(Robot& robot, RobotIo& io);
  void pick_up(Robot& robot, RobotIo& io, int others);
  void decide_at_nest(Robot& robot, RobotIo& io);
  int nest_stimulus(const PheromoneBoard& board, RobotIo& io) const;
  void set_search_target(Robot& robot, RobotIo& io, double turn);
  void set_random_wall_target(Robot& robot, RobotIo& io);

  CpfaParameters uniform_;
  CpfaParameters clustered_;
  bool adaptive_;  // ADMA: switch strategies at the decision points
  AdmaSettings adma_;  // the thresholds and the reading (its CPFA sets are uniform_ and clustered_)
  CpfaSettings settings_;
  Navigation navigation_;
  // The survey's headings with their cosines and sines, computed once (they are the same every tick).
  struct SurveyHeading {
    double angle, cos, sin;
  };
  using SurveyHeadings = std::array<SurveyHeading, kSurveyHeadings>;
  static SurveyHeadings survey_headings();
  SurveyHeadings survey_headings_;
  std::vector<Robot> robots_;
  std::int64_t decision_checked_tick_ = -1;
  bool is_decision_tick_ = false;
};

}  // namespace forage::sim
