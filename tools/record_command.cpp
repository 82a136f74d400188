// forage record STRATEGY -d D --out run.replay [--seed S] [--trial K] [--every SECONDS]
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/build_info.hpp"
#include "core/input_error.hpp"
#include "evaluators/output_schema.hpp"
#include "evaluators/strategy_evaluation.hpp"
#include "sim/replay.hpp"
#include "sim/world.hpp"
#include "tools/commands.hpp"
#include "tools/common_options.hpp"

namespace forage::tools {

namespace {

struct RecordOptions {
  std::string strategy;
  std::string distribution;
  ScenarioOptions scenario;
  std::string out;
  std::uint64_t seed = 1;
  int trial = 0;
  double every = 1.0;
};

int run_record(const RecordOptions& options) {
  const auto [found, distribution, scenario, overrides] =
      load_strategy_run_inputs(options.strategy, options.distribution, options.scenario);
  check_output_path(options.out, "--out");
  const auto& file = found.file;
  check_before_trials(scenario, {distribution}, 1);
  sim::check_motion(scenario, file.strategy, found.path);
  // Frames are counted in the run's own clock (DDSA's is 32 ticks per second).
  const int ticks_per_second = sim::effective_scenario(scenario, file.strategy).ticks_per_second;
  const double every_ticks = options.every * ticks_per_second;
  if (every_ticks < 1.0 - 1e-9 || std::abs(every_ticks - std::round(every_ticks)) > 1e-6)
    throw InputError(fmt::format("--every {}: must be a whole number of ticks (1/{} s for {}) of at least one tick",
                                 options.every, ticks_per_second, file.name));

  // --seed S --trial K records exactly trial K of `forage evaluate --seed S`.
  const std::uint64_t trial_seed = evaluators::trial_seeds(options.seed, options.trial + 1).back();
  const auto recording = sim::record_replay(scenario, file.strategy, distribution, trial_seed,
                                            static_cast<int>(std::lround(every_ticks)));

  evaluators::OutputProvenance provenance;
  provenance.command = command_line();
  provenance.scenario_source = options.scenario.scenario_file.empty() ? "built-in default" : options.scenario.scenario_file;
  provenance.overrides = overrides;
  provenance.scenario = scenario;
  provenance.seeds = fmt::format("trial t uses derive_seed({}, t); this is trial {}", options.seed, options.trial);
  provenance.strategies.push_back(evaluators::record_of(found));
  // The run's row has evaluate's per-run fields (docs/outputs.md).
  nlohmann::json run = evaluators::run_json(options.distribution, file.name, options.trial, trial_seed, recording.result);
  run["delivery_hash"] = fmt::format("{:016x}", recording.result.delivery_hash);
  const nlohmann::json description = {{"provenance", evaluators::provenance_json(provenance)},
                                      {"base_seed", options.seed},
                                      {"every_seconds", options.every},
                                      {"run", run}};
  const std::string bytes = sim::replay_file(recording, description);
  write_file_atomically(options.out, bytes);
  fmt::print("wrote {} ({} frames, {:.1f} MB): {} on {}, seed {} trial {}: {} delivered, delivery hash {:016x}\n",
             options.out, recording.frames, bytes.size() / 1e6, file.name, options.distribution, options.seed,
             options.trial, recording.result.resources_delivered, recording.result.delivery_hash);
  return 0;
}

}  // namespace

void add_record_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<RecordOptions>();
  auto* command = app.add_subcommand(
      "record", "Record one trial (the same run as `evaluate`'s trial K with the same seed) to a replay file");
  command->add_option("strategy", options->strategy, "Strategy file or shipped name (CPFA_u, adma, ddsa, ...)")->required();
  add_distribution_option(*command, options->distribution);
  add_scenario_options(*command, options->scenario);
  command->add_option("--out,-o", options->out, "Replay file to write (e.g. run.replay)")->required();
  add_seed_option(*command, options->seed);
  command->add_option("--trial", options->trial, "Which of evaluate's trials to record (0: the first)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  command->add_option("--every", options->every, "Simulated seconds between frames")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  command->callback([options, &action] { action = [options] { return run_record(*options); }; });
}

}  // namespace forage::tools
