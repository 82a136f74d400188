// forage render STRATEGY --distribution D --at SECONDS --out FILE.png
#include <fmt/format.h>

#include "core/input_error.hpp"
#include "evaluators/strategy_evaluation.hpp"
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
  int trial = 0;
  int trail_seconds = 60;
  int pixels = 1000;
};

int run_render(const RenderOptions& options) {
  const auto [found, distribution, scenario] =
      load_strategy_run_inputs(options.strategy, options.distribution, options.scenario);
  if (options.at > scenario.duration)
    throw InputError(fmt::format("--at {}: must be within the scenario's duration of {} s", options.at, scenario.duration));
  check_output_path(options.out, "--out");
  const auto& file = found.file;
  check_before_trials(scenario, {distribution}, 1);
  sim::check_motion(scenario, file.strategy, found.path);

  // --seed S --trial T draws exactly trial T of `forage evaluate --seed S`.
  const std::uint64_t trial_seed = evaluators::trial_seeds(options.seed, options.trial + 1).back();
  sim::World world(scenario, file.strategy, distribution, trial_seed);
  world.record_trails(options.trail_seconds);
  // The world's clock: DDSA runs at its own rate (sim/world.hpp).
  sim::run_interruptibly(world, std::llround(options.at * world.scenario().ticks_per_second));
  const std::string title =
      fmt::format("{} on {} (placed: {}), seed {} trial {}", file.name, options.distribution,
                  sim::basic_distribution_name(world.current_distribution()), options.seed, options.trial);
  sim::write_arena_picture(world, options.out, {options.pixels, title});
  fmt::print("wrote {} (t = {:.0f} s, {} delivered)\n", options.out, world.time(), world.resources_delivered());
  return 0;
}

}  // namespace

void add_render_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<RenderOptions>();
  auto* command = app.add_subcommand("render", "Draw the arena at a simulated time (trial T of evaluate --seed S) to a PNG or SVG");
  command->add_option("strategy", options->strategy, "Strategy file or shipped name (CPFA_u, adma, ddsa, ...)")->required();
  add_distribution_option(*command, options->distribution);
  add_scenario_options(*command, options->scenario);
  command->add_option("--at", options->at, "Simulated time in seconds")->capture_default_str()->check(CLI::NonNegativeNumber);
  command->add_option("--out,-o", options->out, "Picture to write: SVG when it ends in .svg, else PNG")->required();
  command->add_option("--seed", options->seed, "Base random seed, as forage evaluate's")->capture_default_str();
  command->add_option("--trial", options->trial, "Which trial of forage evaluate --seed S to draw (0: the first)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  command->add_option("--trail", options->trail_seconds, "Seconds of trail drawn behind each robot")
      ->capture_default_str()
      ->check(CLI::Range(0, 3600));
  command->add_option("--pixels", options->pixels, "Image side in pixels")->capture_default_str()->check(CLI::Range(200, 8000));
  command->callback([options, &action] { action = [options] { return run_render(*options); }; });
}

}  // namespace forage::tools
