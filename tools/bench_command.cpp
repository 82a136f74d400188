// forage bench: the simulator benchmark (one core, medians).
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "evaluators/simulation_benchmark.hpp"
#include "tools/commands.hpp"
#include "tools/common_options.hpp"

namespace forage::tools {

namespace {

struct BenchOptions {
  bool json = false;
  bool quick = false;
  std::string strategy = "CPFA_u";
};

int run_bench(const BenchOptions& options) {
  const auto file = sim::load_strategy(resolve_strategy_path(options.strategy));
  const auto cases = evaluators::standard_bench_cases(file.strategy, options.quick);
  nlohmann::json json = nlohmann::json::array();
  std::vector<evaluators::BenchFigure> figures;
  if (!options.json)
    fmt::print("{:<52} {:>10} {:>14} {:>16} {:>12}\n", "case (" + file.name + " on uniform, one core)", "median s",
               "s per sim hour", "robot-ticks/s", "ns/robot-tick");
  for (const auto& bench_case : cases) {
    const auto figure = evaluators::run_bench_case(bench_case);
    figures.push_back(figure);
    if (options.json) {
      json.push_back({{"name", figure.name},
                      {"robots", figure.robots},
                      {"resources", figure.resources},
                      {"arena_size", figure.arena_size},
                      {"simulated_seconds", figure.simulated_seconds},
                      {"median_seconds", figure.median_seconds},
                      {"seconds_per_simulated_hour", figure.seconds_per_simulated_hour},
                      {"robot_ticks_per_second", figure.robot_ticks_per_second},
                      {"nanoseconds_per_robot_tick", figure.nanoseconds_per_robot_tick},
                      {"mean_delivered", figure.mean_delivered}});
    } else {
      fmt::print("{:<52} {:>10.4f} {:>14.4f} {:>16.3e} {:>12.1f}\n", figure.name, figure.median_seconds,
                 figure.seconds_per_simulated_hour, figure.robot_ticks_per_second, figure.nanoseconds_per_robot_tick);
    }
  }
  if (options.json) {
    fmt::print("{}\n", json.dump(2));
    return 0;
  }
  const double base = figures.front().nanoseconds_per_robot_tick;
  fmt::print("\nper-robot-tick cost relative to the default scenario:\n");
  for (const auto& figure : figures)
    fmt::print("  {:<52} {:.2f}x\n", figure.name, figure.nanoseconds_per_robot_tick / base);
  fmt::print("real-time factor of the default scenario: {:.0f}x\n", 3600.0 / figures.front().seconds_per_simulated_hour);
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<BenchOptions>();
  auto* command = app.add_subcommand("bench", "Benchmark the simulator on one core (medians of repeated runs)");
  command->add_flag("--json", options->json, "Print the figures as JSON");
  command->add_flag("--quick", options->quick, "Short runs, one repeat (a smoke test, not a measurement)");
  command->add_option("--strategy", options->strategy, "Strategy to run")->capture_default_str();
  command->callback([options, &action] { action = [options] { return run_bench(*options); }; });
}

}  // namespace forage::tools
