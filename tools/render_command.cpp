// forage render STRATEGY --distribution D --at SECONDS --out FILE.png
// forage render STRATEGY --distribution D --video FILE.mp4|.webm|.gif [--fps F] [--speed X] [--from S] [--to S]
#include <filesystem>

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "evaluators/strategy_evaluation.hpp"
#include "sim/arena_picture.hpp"
#include "sim/arena_video.hpp"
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
  std::string colour = "auto";
  std::string video;
  sim::VideoOptions video_options;
};

sim::RobotColouring colouring(const std::string& choice, const sim::Strategy& strategy) {
  const bool adma = std::holds_alternative<sim::AdmaSettings>(strategy);
  if (choice == "strategy" && !adma) throw InputError("--colour strategy: only an ADMA swarm switches strategies");
  if (choice == "strategy" || (choice == "auto" && adma)) return sim::RobotColouring::strategy;
  return sim::RobotColouring::state;
}

void check_video_options(const RenderOptions& options, const sim::Scenario& scenario) {
  if (sim::video_format_for(options.video).empty())
    throw InputError(fmt::format("--video {}: the file must end in .mp4, .webm or .gif", options.video));
  const auto& video = options.video_options;
  const double to = video.to < 0 ? scenario.duration : video.to;
  if (video.from > scenario.duration || to > scenario.duration)
    throw InputError(fmt::format("--from/--to: must be within the scenario's duration of {} s", scenario.duration));
  if (to < video.from) throw InputError(fmt::format("--to {}: must not be before --from {}", to, video.from));
  check_output_path(options.video, "--video");
}

int run_render(const RenderOptions& options) {
  const auto [found, distribution, scenario, overrides] =
      load_strategy_run_inputs(options.strategy, options.distribution, options.scenario);
  if (options.out.empty() == options.video.empty())
    throw InputError("give one of --out FILE.png|FILE.svg (a still) or --video FILE.mp4|.webm|.gif");
  const auto& file = found.file;
  check_before_trials(scenario, {distribution}, 1);
  sim::check_motion(scenario, file.strategy, found.path);
  const sim::PictureOptions picture_base{options.pixels, "", colouring(options.colour, file.strategy)};
  if (!options.video.empty()) {
    check_video_options(options, scenario);
  } else {
    if (options.at > scenario.duration)
      throw InputError(fmt::format("--at {}: must be within the scenario's duration of {} s", options.at, scenario.duration));
    // The file's name says its format: a .jpg holding PNG bytes would mislead every viewer.
    const auto extension = std::filesystem::path(options.out).extension().string();
    if (extension != ".png" && extension != ".svg")
      throw InputError(fmt::format("--out {}: a still is written as PNG or SVG; the file must end in .png or .svg",
                                   options.out));
    check_output_path(options.out, "--out");
  }

  // --seed S --trial T draws exactly trial T of `forage evaluate --seed S`.
  const std::uint64_t trial_seed = evaluators::trial_seeds(options.seed, options.trial + 1).back();
  sim::World world(scenario, file.strategy, distribution, trial_seed);
  world.record_trails(options.trail_seconds);
  sim::PictureOptions picture = picture_base;
  picture.title = fmt::format("{} on {} (placed: {}), seed {} trial {}", file.name, options.distribution,
                              sim::basic_distribution_name(world.current_distribution()), options.seed, options.trial);
  if (!options.video.empty()) {
    const auto summary = sim::write_arena_video(world, options.video, picture, options.video_options);
    fmt::print("wrote {} ({} frames, {}x{}, {} fps, {:.0f} to {:.0f} s at {}x; {} delivered)\n", options.video,
               summary.frames, summary.width, summary.height, options.video_options.fps, options.video_options.from,
               summary.last_time, options.video_options.speed, world.resources_delivered());
    return 0;
  }
  // The world's clock, not the given scenario's: DDSA brings its own.
  sim::run_interruptibly(world, std::llround(options.at * world.scenario().ticks_per_second));
  sim::write_arena_picture(world, options.out, picture);
  fmt::print("wrote {} (t = {:.0f} s, {} delivered)\n", options.out, world.time(), world.resources_delivered());
  return 0;
}

}  // namespace

void add_render_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<RenderOptions>();
  auto* command = app.add_subcommand(
      "render", "Draw the arena at a simulated time (trial T of evaluate --seed S) to a PNG or SVG, or the run to a video");
  command->add_option("strategy", options->strategy, "Strategy file or shipped name (CPFA_u, adma, ddsa, ...)")->required();
  add_distribution_option(*command, options->distribution);
  add_scenario_options(*command, options->scenario);
  command->add_option("--at", options->at, "Simulated time in seconds (a still)")->capture_default_str()->check(CLI::NonNegativeNumber);
  command->add_option("--out,-o", options->out, "Picture to write (a still): FILE.png or FILE.svg");
  command->add_option("--seed", options->seed, "Base random seed, as forage evaluate's")->capture_default_str();
  command->add_option("--trial", options->trial, "Which trial of forage evaluate --seed S to draw (0: the first)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  command->add_option("--trail", options->trail_seconds, "Seconds of trail drawn behind each robot")
      ->capture_default_str()
      ->check(CLI::Range(0, 3600));
  command->add_option("--pixels", options->pixels, "Image width in pixels")->capture_default_str()->check(CLI::Range(200, 8000));
  command->add_option("--colour", options->colour, "Colour robots by state or by ADMA strategy (auto: strategy for ADMA)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "state", "strategy"}));
  command->add_option("--video", options->video, "Video file to write: .mp4 (H.264), .webm (VP8) or .gif");
  command->add_option("--fps", options->video_options.fps, "Video frames per second")->capture_default_str()->check(CLI::Range(1, 120));
  command->add_option("--speed", options->video_options.speed, "Simulated seconds per video second")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 100000.0));
  command->add_option("--from", options->video_options.from, "Video start, simulated seconds")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  command->add_option("--to", options->video_options.to, "Video end, simulated seconds (default: the scenario's end)")
      ->check(CLI::NonNegativeNumber);
  command->callback([options, &action] { action = [options] { return run_render(*options); }; });
}

}  // namespace forage::tools
