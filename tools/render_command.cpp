// forage render STRATEGY --distribution D --at SECONDS --out FILE.png
#include <fmt/format.h>

#include "core/input_error.hpp"
#include "sim/arena_picture.hpp"
#include "tools/commands.hpp"
#include "tools/common_options.hpp"

namespace forage::tools {

namespace {

struct RenderOptions {
  std::string strategy;
  std::string distribution;
  ScenarioOptions scenario;
  double at = 600.0;
  std::string out;
  std::uint64_t seed = 1;
  int trail_seconds = 60;
  int pixels = 1000;
};

int run_render(const RenderOptions& options) {
  const auto [file, distribution, scenario] =
      load_strategy_run_inputs(options.strategy, options.distribution, options.scenario);
  if (options.at > scenario.duration)
    throw InputError(fmt::format("--at {}: must be within the scenario's duration of {} s", options.at, scenario.duration));
  check_output_path(options.out, "--out");

  sim::World world(scenario, file.strategy, distribution, options.seed);
  world.record_trails(options.trail_seconds);
  world.run_until(std::llround(options.at * scenario.ticks_per_second));
  const std::string title = fmt::format("{} on {} (placed: {}), seed {}", file.name, options.distribution,
                                        sim::basic_distribution_name(world.current_distribution()), options.seed);
  sim::write_arena_picture(world, options.out, {options.pixels, title});
  fmt::print("wrote {} (t = {:.0f} s, {} delivered)\n", options.out, world.time(), world.resources_delivered());
  return 0;
}

}  // namespace

void add_render_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<RenderOptions>();
  auto* command = app.add_subcommand("render", "Draw the arena at a simulated time to a PNG");
  command->add_option("strategy", options->strategy, "Strategy file or shipped name (CPFA_u, adma, ddsa, ...)")->required();
  add_distribution_option(*command, options->distribution);
  add_scenario_options(*command, options->scenario);
  command->add_option("--at", options->at, "Simulated time in seconds")->capture_default_str()->check(CLI::NonNegativeNumber);
  command->add_option("--out,-o", options->out, "PNG file to write")->required();
  add_seed_option(*command, options->seed);
  command->add_option("--trail", options->trail_seconds, "Seconds of trail drawn behind each robot")
      ->capture_default_str()
      ->check(CLI::Range(0, 3600));
  command->add_option("--pixels", options->pixels, "Image side in pixels")->capture_default_str()->check(CLI::Range(200, 8000));
  command->callback([options, &action] { action = [options] { return run_render(*options); }; });
}

}  // namespace forage::tools
