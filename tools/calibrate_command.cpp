// forage calibrate ADMA_FILE --out DIR: ADMA's two thresholds tuned by the GA
// (experiments/adma_calibration.hpp has the objective, seeds and files).
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "core/build_info.hpp"
#include "core/input_error.hpp"
#include "core/names.hpp"
#include "experiments/adma_calibration.hpp"
#include "ga/settings.hpp"
#include "tools/commands.hpp"
#include "tools/common_options.hpp"

namespace forage::tools {

namespace {

struct CalibrateOptions {
  std::string adma;
  std::string out;
  std::string name;
  std::string specialists;
  std::string objective = "worst-ratio";
  ScenarioOptions scenario;
  std::uint64_t seed = 1;
  int threads = 0;
};

int run_calibrate(const CalibrateOptions& options) {
  // Everything is read and checked before any trial runs or any file is written.
  experiments::CalibrateRequest request;
  request.directory = options.out;
  request.name = options.name;
  request.threads = options.threads;
  std::vector<sim::FoundStrategy> specialists;
  if (!options.specialists.empty())
    specialists = sim::find_strategy_list(options.specialists, params_directory(), "--specialists");
  request.inputs = experiments::calibration_inputs(find_strategy_option(options.adma, "ADMA_FILE"), specialists);

  Overrides overrides(options.scenario.settings);
  auto& config = request.config;
  config.ga = ga::load_ga_settings_text(ga::canonical_settings_text(experiments::default_calibration_ga()),
                                        "calibration's GA defaults", &overrides);
  config.ga.seed = options.seed;
  config.objective = experiments::parse_calibration_objective(options.objective);
  config.scenario = load_scenario_options(options.scenario, overrides);
  experiments::take_calibration_settings(overrides, config);
  std::vector<std::string> known = ga::ga_setting_keys();
  for (const char* key : {"calibration_runs", "validation_runs", "calibration_finalists"}) known.push_back(key);
  for (const auto& key : sim::scenario_keys()) known.push_back(key);
  overrides.reject_unused(known);
  if (!options.name.empty())
    if (const std::string problem = file_name_problem(options.name); !problem.empty())
      throw InputError(fmt::format("--name {}: {}", shell_quoted(options.name), problem));
  check_before_trials(config.scenario, {sim::Distribution::uniform, sim::Distribution::clustered,
                                        sim::Distribution::powerlaw, sim::Distribution::jumble,
                                        sim::Distribution::mystery},
                      options.threads);

  request.provenance.command = command_line();
  request.provenance.scenario_source = options.scenario.scenario_file.empty() ? "built-in default"
                                                                              : options.scenario.scenario_file;
  request.provenance.overrides = overrides.entries();

  const auto outcome = experiments::run_calibration(request);
  if (outcome.already_complete) {
    fmt::print("{} already holds this calibration ({} generations); nothing was run. Calibrated file: {}\n",
               options.out, outcome.state.generation, outcome.calibrated_file);
    return 0;
  }
  if (outcome.interrupted) {
    fmt::print(stderr, "forage: interrupted after generation {}; continue with the same command\n",
               outcome.state.generation);
    return 130;
  }
  const auto& result = *outcome.result;
  const auto& start = result.candidates[0];
  const auto& chosen = result.candidates[result.chosen];
  if (outcome.resumed_at > 0) fmt::print("Resumed after generation {}\n", outcome.resumed_at);
  if (request.config.objective == experiments::CalibrationObjective::shares) {
    const auto& t = chosen.thresholds;
    fmt::print("Fitted to the paper's CPFA_u shares after {} generations: theta_1 {} theta_2 {} n {} r {} c_1 {} "
               "c_2 {} ({}), logit misfit {:.4f} on {} fresh runs per distribution (starting settings: {:.4f})\n",
               outcome.state.generation, t.pickup, t.nest, t.exponent, t.radius, t.pickup_count, t.nest_count,
               chosen.source, chosen.share_misfit, request.config.validation_runs, start.share_misfit);
    bool reached = true;
    for (std::size_t d = 0; d < experiments::objective_distributions().size(); ++d) {
      const auto& share = chosen.distributions[d].uniform_strategy_share;
      const double paper = experiments::kPaperUniformShares[d];
      reached = reached && std::abs(share.share - paper) <= experiments::kShareTolerance;
      fmt::print("  {:<10} CPFA_u share {:.1f}% [{:.1f}, {:.1f}]  paper {:.2f}%\n",
                 sim::distribution_name(chosen.distributions[d].distribution), 100 * share.share,
                 100 * share.ci95_low, 100 * share.ci95_high, 100 * paper);
    }
    fmt::print("{}\n", reached ? "This reading reaches the three shares at once (each within 2 points)."
                               : "This reading does not reach the three shares at once (see report.md).");
    fmt::print("Calibrated file: {}\nReport:          {}/report.md\n", outcome.calibrated_file, options.out);
    return 0;
  }
  fmt::print("Calibrated after {} generations: theta_1 {} theta_2 {} ({}), worst ratio to the best specialist {:.3f} "
             "on {} fresh runs per distribution (starting thresholds {} / {}: {:.3f})\n",
             outcome.state.generation, chosen.thresholds.pickup, chosen.thresholds.nest, chosen.source,
             chosen.objective, request.config.validation_runs, start.thresholds.pickup, start.thresholds.nest,
             start.objective);
  for (const auto& score : chosen.distributions)
    fmt::print("  {:<10} ADMA / {:<8} {:.3f} [{:.3f}, {:.3f}]  CPFA_u share {:.1f}%\n",
               sim::distribution_name(score.distribution), score.best_specialist, score.ratio, score.ratio_ci95.low,
               score.ratio_ci95.high, 100.0 * score.uniform_strategy_share.share);
  fmt::print("Calibrated file: {}\nReport:          {}/report.md\n", outcome.calibrated_file, options.out);
  return 0;
}

}  // namespace

void add_calibrate_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<CalibrateOptions>();
  auto* command = app.add_subcommand(
      "calibrate",
      "Tune an ADMA file's pickup and nest thresholds with the GA: maximise the worst over uniform, clustered and "
      "powerlaw of ADMA's mean / the best CPFA specialist's mean (resumable: run it again to continue)");
  command->add_option("ADMA_FILE", options->adma, "The ADMA strategy to calibrate (a file or a library name)")
      ->required();
  command->add_option("--out,-o", options->out, "Run directory (created; the same command again continues it)")
      ->required();
  command->add_option("--name", options->name, "Name of the calibrated file (default: the ADMA file's name + _calibrated)");
  command
      ->add_option("--specialists", options->specialists,
                   "Comma-separated CPFA strategies ADMA is measured against (default: every CPFA file beside ADMA_FILE)")
      ->type_name("LIST");
  command->add_option("--seed", options->seed, "GA random seed (same seed, same calibration)")
      ->capture_default_str()
      ->check(seed_validator());
  command->add_option("--objective", options->objective,
                      "worst-ratio: maximise ADMA's worst ratio to the best specialist; shares: fit ADMA's CPFA_u "
                      "shares to the paper's Figure 2 (99.7 / 8.96 / 24.13% on uniform / clustered / powerlaw), "
                      "fitting the reading's exponent or radius too where it has one")
      ->capture_default_str()
      ->check(CLI::IsMember({"worst-ratio", "shares"}));
  add_threads_option(*command, options->threads);
  add_scenario_options(*command, options->scenario);
  command->footer(
      "--set also takes the GA's keys (calibration defaults: population=12 generations=10 trials=1 elites=2) and "
      "calibration_runs=4 (runs per distribution per GA trial), validation_runs=20, calibration_finalists=3.");
  command->callback([options, &action] { action = [options] { return run_calibrate(*options); }; });
}

}  // namespace forage::tools
