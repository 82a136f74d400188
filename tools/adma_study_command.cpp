// forage adma-study --out DIR: every ADMA reading, calibrated by both
// objectives on both libraries, compared on all five distributions
// (experiments/adma_study.hpp has the stages and files).
#include <algorithm>
#include <cstdio>
#include <thread>

#include <fmt/format.h>

#include "core/build_info.hpp"
#include "core/progress_bar.hpp"
#include "comparison/comparison.hpp"
#include "experiments/adma_study.hpp"
#include "ga/settings.hpp"
#include "sim/strategy_library.hpp"
#include "tools/commands.hpp"
#include "tools/common_options.hpp"

namespace forage::tools {

namespace {

struct AdmaStudyOptions {
  std::string out;
  std::string readings = "today,steep,gate,radius,recent";
  std::string libraries = "published,evolved";
  std::string objectives = "worst-ratio,shares";
  std::string published;
  std::string evolved;
  int runs = 100;
  int population = 20;
  int generations = 20;
  int calibration_runs = 8;
  int validation_runs = 100;
  std::uint64_t seed = 1;
  int threads = 0;
  bool dry_run = false;
  double pace = 0.0;
  ScenarioOptions scenario;
};

// --dry-run: the stages, their trials and state, simulated hours and a wall
// time, from the directory as it is; nothing is run or written.
int print_plan(const experiments::AdmaStudyRequest& request, const AdmaStudyOptions& options) {
  experiments::check_adma_study_directory(request);
  const auto stages = experiments::adma_study_plan(request);
  std::size_t width = 5;
  for (const auto& stage : stages) width = std::max(width, stage.name.size());
  fmt::print("ADMA study plan for {} (dry run: nothing is run or written)\n", request.directory);
  fmt::print("{} readings x {} libraries x {} objectives; calibrations: population {} x {} generations, {} run(s) a "
             "GA trial, {} re-scoring runs; comparisons: {} runs a cell; scenario: {} robots, {} s\n\n",
             request.readings.size(), request.libraries.size(), request.objectives.size(),
             request.calibration.ga.population, request.calibration.ga.generations, request.calibration.runs,
             request.calibration.validation_runs, request.compare_runs, request.calibration.scenario.robots,
             request.calibration.scenario.duration);
  fmt::print("{:<{}}  {:<24}  {:>11}  {:>11}\n", "stage", width, "state", "trials", "left");
  std::int64_t total = 0, left = 0;
  for (const auto& stage : stages) {
    fmt::print("{:<{}}  {:<24}  {:>11}  {:>11}\n", stage.name, width, stage.state, count_text(stage.trials),
               count_text(stage.trials_left));
    total += stage.trials;
    left += stage.trials_left;
  }
  const double hours = static_cast<double>(left) * request.calibration.scenario.duration / 3600.0;
  fmt::print("\nTrials: {} left of {} (calibrations: upper bounds); {:.0f} simulated hours left\n", count_text(left),
             count_text(total), hours);
  // The pace: given, else measured by this study's calibrations, else the reference figure scaled to the scenario.
  const double measured = experiments::adma_study_measured_pace(request);
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const double threads = options.threads > 0 ? options.threads : cores;
  std::string source;
  double seconds_per_trial = 0.0;
  if (options.pace > 0.0) {
    seconds_per_trial = options.pace;
    source = "--pace";
  } else if (measured > 0.0) {
    seconds_per_trial = measured;
    source = "measured by this study's calibrations so far";
  } else {
    const auto& scenario = request.calibration.scenario;
    seconds_per_trial = experiments::kReferenceTrialSeconds * scenario.robots * scenario.duration / (24.0 * 3600.0) /
                        threads;
    source = fmt::format("a reference of {} CPU s per trial of 24 robots for 3600 s, scaled to this scenario, over {} "
                         "thread(s); no stage has run yet: --pace, or `forage bench`, gives this machine's",
                         experiments::kReferenceTrialSeconds, threads);
  }
  fmt::print("Wall time: about {} ({:.3g} s a trial: {})\n",
             duration_text(seconds_per_trial * static_cast<double>(left)), seconds_per_trial, source);
  return 0;
}

int run_adma_study(const AdmaStudyOptions& options) {
  experiments::AdmaStudyRequest request;
  request.directory = options.out;
  std::vector<std::string> known;
  for (const auto& reading : experiments::adma_readings()) known.push_back(reading.name);
  request.readings = evaluators::parse_name_list(options.readings, known, "--readings");
  const std::string params = params_directory();
  request.libraries.clear();
  for (const auto& library : evaluators::parse_name_list(options.libraries, {"published", "evolved"}, "--libraries"))
    request.libraries.push_back(
        {library, library == "published" ? (options.published.empty() ? params : options.published)
                                         : (options.evolved.empty() ? params + "/evolved" : options.evolved)});
  request.objectives.clear();
  for (const auto& objective : evaluators::parse_name_list(options.objectives, {"worst-ratio", "shares"}, "--objectives"))
    request.objectives.push_back(experiments::parse_calibration_objective(objective));
  request.ddsa = sim::find_strategy("DDSA", params, "library").path;
  Overrides overrides(options.scenario.settings);
  auto& calibration = request.calibration;
  calibration.ga = experiments::default_calibration_ga();
  calibration.ga.population = options.population;
  calibration.ga.generations = options.generations;
  calibration.ga.seed = options.seed;
  calibration.runs = options.calibration_runs;
  calibration.validation_runs = options.validation_runs;
  calibration.scenario = load_scenario_options(options.scenario, overrides);
  overrides.reject_unused(sim::scenario_keys());
  request.compare_runs = options.runs;
  request.seed = options.seed;
  request.threads = options.threads;
  request.command = command_line();
  check_before_trials(calibration.scenario,
                      {sim::Distribution::uniform, sim::Distribution::clustered, sim::Distribution::powerlaw,
                       sim::Distribution::jumble, sim::Distribution::mystery},
                      options.threads);
  if (options.dry_run) return print_plan(request, options);
  const auto trials = experiments::adma_study_trials_left(request);
  fmt::print("ADMA study: {} readings x {} libraries x {} objectives; at most {} trials left ({:.0f} simulated hours; "
             "--dry-run prints every stage and a wall-time estimate)\n",
             request.readings.size(), request.libraries.size(), request.objectives.size(), trials,
             static_cast<double>(trials) * calibration.scenario.duration / 3600.0);
  std::fflush(stdout);  // before the stages' progress on stderr
  const auto outcome = experiments::run_adma_study(request);
  if (outcome.interrupted) {
    fmt::print(stderr, "forage: interrupted; every finished stage and the state of the one in progress are saved.\n"
                       "Continue with the same command.\n");
    return 130;
  }
  fmt::print("Report: {}\n", outcome.report);
  return 0;
}

}  // namespace

void add_adma_study_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<AdmaStudyOptions>();
  auto* command = app.add_subcommand(
      "adma-study",
      "Does ADMA's flexibility hold? Every reading of the ADMA paper calibrated by both objectives on both libraries, "
      "then compared with the CPFA sets and DDSA on all five distributions (resumable: run it again to continue)");
  command->add_option("--out,-o", options->out, "Study directory (created; the same command again continues it)")
      ->required();
  command->add_option("--readings", options->readings, "Comma-separated readings (docs/model.md section 6)")
      ->capture_default_str();
  command->add_option("--libraries", options->libraries, "Comma-separated: published, evolved")->capture_default_str();
  command->add_option("--objectives", options->objectives, "Comma-separated calibration objectives: worst-ratio, shares")
      ->capture_default_str();
  command->add_option("--published", options->published, "The published library (default: params/)");
  command->add_option("--evolved", options->evolved, "The evolved library (default: params/evolved/)");
  command->add_option("--runs,-n", options->runs, "Comparison runs per algorithm per distribution")
      ->capture_default_str()
      ->check(CLI::Range(2, 100000));
  command->add_option("--calibration-population", options->population, "GA population of each calibration")
      ->capture_default_str()
      ->check(CLI::Range(2, 100000));
  command->add_option("--calibration-generations", options->generations, "GA generations of each calibration")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  command->add_option("--calibration-runs", options->calibration_runs, "Runs per distribution per GA trial")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  command->add_option("--validation-runs", options->validation_runs, "Runs per distribution when re-scoring")
      ->capture_default_str()
      ->check(CLI::Range(2, 100000));
  command->add_option("--seed", options->seed, "Seed of every stage")->capture_default_str()->check(seed_validator());
  auto* dry_run = command->add_flag("--dry-run", options->dry_run,
                    "Print the plan (every stage, its trials and state, simulated hours, a wall-time estimate) and "
                    "run nothing");
  command->add_option("--pace", options->pace,
                      "Wall seconds per trial for --dry-run's estimate (default: measured by the study so far, else a "
                      "reference figure)")
      ->check(CLI::Range(1e-6, 1e6))
      ->needs(dry_run);
  add_threads_option(*command, options->threads);
  add_scenario_options(*command, options->scenario);
  command->callback([options, &action] { action = [options] { return run_adma_study(*options); }; });
}

}  // namespace forage::tools
