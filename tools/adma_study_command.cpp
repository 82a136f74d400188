// forage adma-study --out DIR: every ADMA reading, calibrated by both
// objectives on both libraries, compared on all five distributions
// (experiments/adma_study.hpp has the stages and files).
#include <cstdio>

#include <fmt/format.h>

#include "core/build_info.hpp"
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
  ScenarioOptions scenario;
};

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
  const auto trials = experiments::adma_study_trials_left(request);
  fmt::print("ADMA study: {} readings x {} libraries x {} objectives; at most {} trials left ({:.0f} simulated hours; "
             "`forage bench` gives this machine's pace)\n",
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
  add_threads_option(*command, options->threads);
  add_scenario_options(*command, options->scenario);
  command->callback([options, &action] { action = [options] { return run_adma_study(*options); }; });
}

}  // namespace forage::tools
