// The simulator benchmark of forage bench: whole runs on one core, repeated, median reported.
#include "benchmarks/simulation_benchmark.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/random.hpp"
#include "sim/trial.hpp"
#include "sim/world.hpp"

namespace forage::evaluators {

sim::Scenario scaled_scenario(const sim::Scenario& base, int robots, double duration) {
  sim::Scenario scenario = base;
  const double factor = static_cast<double>(robots) / base.robots;
  scenario.robots = robots;
  scenario.arena_size = base.arena_size * std::sqrt(factor);
  scenario.resources = static_cast<int>(std::lround(base.resources * factor));
  scenario.start_columns = static_cast<int>(std::ceil(std::sqrt(robots * 1.5)));
  scenario.start_rows = (robots + scenario.start_columns - 1) / scenario.start_columns;
  scenario.duration = duration;
  return scenario;
}

std::vector<BenchCase> standard_bench_cases(const sim::Strategy& strategy, bool quick) {
  const sim::Scenario base = sim::default_scenario();
  const int repeats = quick ? 1 : 5;
  // Every case simulates a full hour (the start-up crowd weighs the same in each).
  const double short_run = quick ? 60.0 : 3600.0;
  std::vector<BenchCase> cases;
  sim::Scenario default_run = base;
  if (quick) default_run.duration = 300.0;
  cases.push_back({"default scenario (24 robots, 1280 resources, 30 m)", default_run, strategy,
                   sim::Distribution::uniform, repeats});
  sim::Scenario dense = base;
  dense.resources = 128000;
  dense.arena_size = 300.0;
  dense.duration = quick ? 300.0 : 3600.0;
  cases.push_back({"128000 resources, 300 m arena, 24 robots", dense, strategy, sim::Distribution::uniform,
                   quick ? 1 : 3});
  for (const int robots : {24, 240, 960})
    cases.push_back({"constant density, " + std::to_string(robots) + " robots", scaled_scenario(base, robots, short_run),
                     strategy, sim::Distribution::uniform, quick ? 1 : 3});
  // The same swarms with pickups made impossible: nobody returns, so there is
  // no traffic jam at the single nest. The difference from the cases above is
  // the cost of congestion, not of the data structures.
  for (const int robots : {24, 240, 960}) {
    sim::Scenario spread = scaled_scenario(base, robots, short_run);
    spread.pickup_range = 0.001;
    cases.push_back({"constant density, no pickups, " + std::to_string(robots) + " robots", spread, strategy,
                     sim::Distribution::uniform, quick ? 1 : 3});
  }
  sim::Scenario large = scaled_scenario(base, 1000, short_run);
  large.resources = 100000;
  large.arena_size = 300.0;
  cases.push_back({"1000 robots, 100000 resources, 300 m arena", large, strategy, sim::Distribution::uniform,
                   quick ? 1 : 3});
  // The reference engine on the same runs (the same seeds), last.
  for (const int fast_case : {0, 3}) {
    BenchCase reference = cases[static_cast<std::size_t>(fast_case)];
    reference.name += ", reference engine";
    reference.engine = sim::Engine::reference;
    reference.reference_for = fast_case;
    cases.push_back(reference);
  }
  return cases;
}

namespace {

struct BenchRun {
  double seconds;
  sim::RunResult result;
};

BenchRun run_once(const BenchCase& bench_case, int repeat) {
  const auto start = std::chrono::steady_clock::now();
  sim::RunResult result = sim::run_trial(bench_case.scenario, bench_case.strategy, bench_case.distribution,
                                         derive_seed(2024, static_cast<std::uint64_t>(repeat)), bench_case.engine);
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), std::move(result)};
}

BenchFigure figure_of(const BenchCase& bench_case, const std::vector<BenchRun>& runs) {
  std::vector<double> seconds;
  double delivered = 0.0;
  for (const auto& run : runs) {
    seconds.push_back(run.seconds);
    delivered += run.result.resources_delivered;
  }
  std::sort(seconds.begin(), seconds.end());
  const double median = seconds[seconds.size() / 2];
  const sim::Scenario& s = bench_case.scenario;
  const double robot_ticks = static_cast<double>(s.total_ticks()) * s.robots;
  BenchFigure figure;
  figure.name = bench_case.name;
  figure.robots = s.robots;
  figure.resources = s.resources;
  figure.arena_size = s.arena_size;
  figure.simulated_seconds = s.duration;
  figure.median_seconds = median;
  figure.seconds_per_simulated_hour = median * 3600.0 / s.duration;
  figure.robot_ticks_per_second = robot_ticks / median;
  figure.nanoseconds_per_robot_tick = median * 1e9 / robot_ticks;
  figure.mean_delivered = delivered / static_cast<double>(runs.size());
  figure.first_delivery_hash = runs.front().result.delivery_hash;
  return figure;
}

}  // namespace

BenchFigure run_bench_case(const BenchCase& bench_case) {
  std::vector<BenchRun> runs;
  for (int repeat = 0; repeat < bench_case.repeats; ++repeat) runs.push_back(run_once(bench_case, repeat));
  return figure_of(bench_case, runs);
}

std::pair<BenchFigure, BenchFigure> run_bench_pair(const BenchCase& fast_case, const BenchCase& reference_case) {
  std::vector<BenchRun> fast, reference;
  for (int repeat = 0; repeat < std::max(fast_case.repeats, reference_case.repeats); ++repeat) {
    fast.push_back(run_once(fast_case, repeat));
    reference.push_back(run_once(reference_case, repeat));
  }
  return {figure_of(fast_case, fast), figure_of(reference_case, reference)};
}

RobotTimeSplit profile_robot_time(const sim::Scenario& scenario, const sim::Strategy& strategy,
                                  sim::Distribution distribution) {
  sim::World world(scenario, strategy, distribution, derive_seed(2024, 0));
  world.enable_profiling(true);
  world.run_to_end();
  const sim::StepProfile& profile = world.profile();
  RobotTimeSplit split;
  const double robot_seconds = profile.lone_seconds + profile.crowd_seconds;
  if (profile.robot_ticks == 0 || robot_seconds <= 0) return split;
  split.lone_share_of_robot_ticks = static_cast<double>(profile.lone_robot_ticks) / profile.robot_ticks;
  split.lone_share_of_time = profile.lone_seconds / robot_seconds;
  split.bound_if_alone_robots_were_free = profile.crowd_seconds > 0 ? robot_seconds / profile.crowd_seconds : 0;
  return split;
}

}  // namespace forage::evaluators
