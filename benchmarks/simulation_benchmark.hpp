#pragma once
// The simulator benchmark behind `forage bench`: whole runs on one core,
// repeated, median reported (absolute times drift between machines; compare
// ratios measured in one run).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sim/scenario.hpp"
#include "sim/strategy.hpp"
#include "sim/trial.hpp"

namespace forage::evaluators {

struct BenchCase {
  std::string name;
  sim::Scenario scenario;
  sim::Strategy strategy;
  sim::Distribution distribution;
  int repeats;
  sim::Engine engine = sim::Engine::fast;
  int reference_for = -1;  // a reference-engine run: the index of the fast case it times
};

struct BenchFigure {
  std::string name;
  int robots;
  int resources;
  double arena_size;
  double simulated_seconds;
  double median_seconds;        // wall time of one run
  double seconds_per_simulated_hour;
  double robot_ticks_per_second;
  double nanoseconds_per_robot_tick;
  double mean_delivered;
  std::uint64_t first_delivery_hash;  // of the first repeat: a reference run and its fast case must agree
};

// A scenario grown from `base` to `robots` robots at the same robot and
// resource density (the arena side scales with sqrt(robots)).
sim::Scenario scaled_scenario(const sim::Scenario& base, int robots, double duration);

// The standard cases: default scenario; 128,000 resources on 300 m; 24, 240
// and 960 robots at constant density; 1,000 robots and 100,000 resources on
// 300 m; then the default scenario and the 240-robot swarm again on the
// reference engine, the yardstick of the fast engine's speed-up (the same
// seeds, so the same runs). `quick` shortens them for smoke tests.
std::vector<BenchCase> standard_bench_cases(const sim::Strategy& strategy, bool quick);

BenchFigure run_bench_case(const BenchCase& bench_case);
// A case and its reference-engine twin, their repeats alternated (fast,
// reference, fast, ...) so that a machine speeding up or slowing down during
// the bench weighs on both alike: {fast figure, reference figure}.
std::pair<BenchFigure, BenchFigure> run_bench_pair(const BenchCase& fast_case, const BenchCase& reference_case);

// Where one run's robot time goes: a run with per-robot timing (slower than a
// plain run; the clock's own cost is taken off each sample), split by whether
// the robot was provably alone, with no other robot within sensing reach.
struct RobotTimeSplit {
  double lone_share_of_robot_ticks = 0;  // fraction of robot-ticks with the robot alone
  double lone_share_of_time = 0;         // fraction of the robots' physics and controller time spent on them
  // The speed-up an engine would have if alone robots cost nothing at all
  // (Amdahl's bound on skipping their ticks): all robot time / crowd time.
  double bound_if_alone_robots_were_free = 0;
};
RobotTimeSplit profile_robot_time(const sim::Scenario& scenario, const sim::Strategy& strategy,
                                  sim::Distribution distribution);

}  // namespace forage::evaluators
