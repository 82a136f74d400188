#include "evaluators/simulation_benchmark.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/random.hpp"
#include "sim/trial.hpp"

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

BenchFigure run_bench_case(const BenchCase& bench_case) {
  std::vector<double> seconds;
  double delivered = 0.0;
  std::uint64_t first_hash = 0;
  for (int repeat = 0; repeat < bench_case.repeats; ++repeat) {
    const auto start = std::chrono::steady_clock::now();
    const sim::RunResult result = sim::run_trial(bench_case.scenario, bench_case.strategy, bench_case.distribution,
                                                 derive_seed(2024, static_cast<std::uint64_t>(repeat)),
                                                 bench_case.engine);
    if (repeat == 0) first_hash = result.delivery_hash;
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    delivered += result.resources_delivered;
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
  figure.mean_delivered = delivered / bench_case.repeats;
  figure.first_delivery_hash = first_hash;
  return figure;
}

}  // namespace forage::evaluators
