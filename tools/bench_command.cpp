// forage bench: the simulator benchmark (one core, medians).
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/progress_bar.hpp"
#include "evaluators/ga_benchmark.hpp"
#include "evaluators/simulation_benchmark.hpp"
#include "tools/commands.hpp"
#include "tools/common_options.hpp"

namespace forage::tools {

namespace {

struct BenchOptions {
  bool json = false;
  bool quick = false;
  std::string strategy = "CPFA_u";
  bool ga = false;
  int ga_generations = 2;
};

// The GA benchmark: generations at 1 and 2 threads, GA overhead, and the
// projected wall time of a paper-scale evolution.
int run_ga_bench(const BenchOptions& options) {
  evaluators::GaBenchmarkSettings settings;
  settings.generations = options.ga_generations;
  if (options.quick) settings.population = 10, settings.trials = 2, settings.scenario.duration = 300;
  if (!options.json)
    fmt::print("GA generation, population {} x {} trials, default scenario ({} s simulated), {} generation(s) each:\n",
               settings.population, settings.trials, settings.scenario.duration, settings.generations);
  const auto result = evaluators::run_ga_benchmark(settings, [&](const evaluators::GaBenchmarkFigure& figure) {
    if (!options.json)
      fmt::print("  {} thread(s): {:.2f} s per generation, {:.1f} trials/s, GA overhead {:.4f}%\n", figure.threads,
                 figure.seconds_per_generation, figure.trials_per_second, 100 * figure.overhead_share);
  });
  if (options.json) {
    nlohmann::json json = {{"speedup", result.speedup},
                           {"projected_threads", result.projected_threads},
                           {"projected_paper_seconds", result.projected_paper_seconds}};
    for (const auto& figure : result.figures)
      json["figures"].push_back({{"threads", figure.threads},
                                 {"seconds_per_generation", figure.seconds_per_generation},
                                 {"simulation_seconds_per_generation", figure.simulation_seconds_per_generation},
                                 {"overhead_share", figure.overhead_share},
                                 {"trials_per_second", figure.trials_per_second}});
    fmt::print("{}\n", json.dump(2));
    return 0;
  }
  fmt::print("speed-up {} vs 1 thread: {:.2f}x\n", result.projected_threads, result.speedup);
  if (options.quick)
    fmt::print("(--quick runs a reduced generation: no paper-scale projection; run without --quick)\n");
  else
    fmt::print("projected paper-scale evolution (population 100, 100 generations, 8 trials) on {} thread(s): {:.1f} minutes\n",
               result.projected_threads, result.projected_paper_seconds / 60);
  return 0;
}

int run_bench(const BenchOptions& options) {
  if (options.ga) return run_ga_bench(options);
  const auto file = find_strategy_option(options.strategy, "--strategy").file;
  const auto cases = evaluators::standard_bench_cases(file.strategy, options.quick);
  nlohmann::json json = nlohmann::json::array();
  std::vector<evaluators::BenchFigure> figures;
  if (!options.json)
    fmt::print("{:<52} {:>10} {:>14} {:>16} {:>12}\n", "case (" + file.name + " on uniform, one core)", "median s",
               "s per sim hour", "robot-ticks/s", "ns/robot-tick");
  // Progress on stderr, per case (the table goes to stdout).
  ProgressBar progress(fmt::format("bench ({} cases)", cases.size()), static_cast<std::int64_t>(cases.size()));
  for (const auto& bench_case : cases) {
    progress.set_status(bench_case.name);
    const auto figure = evaluators::run_bench_case(bench_case);
    progress.advance();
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
  progress.finish();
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
  command->add_flag("--ga", options->ga, "Benchmark GA generations instead: 1 vs 2 threads, overhead, paper-scale projection");
  command->add_option("--generations", options->ga_generations, "With --ga: generations measured per thread count")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  command->callback([options, &action] { action = [options] { return run_bench(*options); }; });
}

}  // namespace forage::tools
