// forage compare --out DIR: the published comparison (docs/model.md section 8) in one
// command: every algorithm on every distribution, statistics against ADMA,
// box plots, ADMA's strategy share and a one-page report.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/build_info.hpp"
#include "core/input_error.hpp"
#include "core/interruption.hpp"
#include "core/run_directory.hpp"
#include "core/run_lock.hpp"
#include "comparison/comparison.hpp"
#include "comparison/comparison_report.hpp"
#include "comparison/comparison_state.hpp"
#include "sim/world.hpp"
#include "tools/commands.hpp"
#include "tools/common_options.hpp"

namespace forage::tools {

namespace {

struct CompareOptions {
  std::string out;
  std::vector<std::string> distributions;  // as given: commas or spaces, as bench takes them; empty: every one
  std::string algorithms;     // comma-separated; empty: every algorithm
  int runs = 100;
  std::uint64_t seed = 1;
  int threads = 0;
  ScenarioOptions scenario;
  bool force = false;
  std::string resume;  // --resume DIR: finish an interrupted comparison
};

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ",") + name;
  return text;
}


// Refuses an output directory that cannot be used, before any work is done.
void check_output_directory(const std::string& out, bool force) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path path(out);
  if (fs::exists(path, error)) {
    if (!fs::is_directory(path, error)) throw InputError("--out " + out + ": exists and is not a directory");
    if (!force && fs::exists(path / evaluators::kComparisonPlanFile, error))
      throw InputError("--out " + out + ": holds an unfinished comparison; finish it with forage compare --resume " +
                       shell_quoted(out) + " (or give --force to start over)");
    if (!force && !holds_only_startup_files(out, {}))
      throw InputError("--out " + out + ": the directory exists and is not empty (give --force to overwrite the "
                       "comparison files in it)");
    return;
  }
  // The nearest existing ancestor must be a directory we can create inside.
  fs::path ancestor = fs::absolute(path, error).parent_path();
  while (!ancestor.empty() && !fs::exists(ancestor, error) && ancestor != ancestor.parent_path())
    ancestor = ancestor.parent_path();
  if (!fs::is_directory(ancestor, error))
    throw InputError("--out " + out + ": cannot be created (" + ancestor.string() + " is not a directory)");
}

// A new comparison from the command line: plan and record, every input checked.
void plan_from_options(const CompareOptions& options, evaluators::ComparisonPlan& plan,
                       evaluators::ComparisonRecord& record) {
  const auto found = sim::find_strategy_list(
      options.algorithms.empty() ? evaluators::kDefaultComparisonAlgorithms : options.algorithms, params_directory(),
      "--algorithms");
  const auto chosen_distributions =
      options.distributions.empty()
          ? sim::distribution_names()
          : evaluators::parse_name_list(fmt::format("{}", fmt::join(options.distributions, ",")),
                                        sim::distribution_names(), "--distributions");

  Overrides overrides(options.scenario.settings);
  const auto scenario = load_scenario_options(options.scenario, overrides);
  overrides.reject_unused(sim::scenario_keys());

  plan.runs = options.runs;
  plan.seed = options.seed;
  for (const auto& name : chosen_distributions) plan.distributions.push_back(sim::parse_distribution(name, "--distributions"));
  std::vector<std::string> chosen_algorithms;
  for (const auto& strategy : found) {
    plan.algorithms.push_back(
        {strategy.file.name, strategy.path, strategy.file.strategy, strategy.files, strategy.hashes});
    chosen_algorithms.push_back(strategy.path);
  }
  record.scenario_source = options.scenario.scenario_file;
  record.settings = overrides.entries();
  record.scenario = scenario;
  record.command = fmt::format("forage compare --out {} --distributions {} --algorithms {} --runs {} --seed {}",
                               shell_quoted(options.out), joined(chosen_distributions), joined(chosen_algorithms),
                               plan.runs, plan.seed);
  if (!options.scenario.scenario_file.empty()) record.command += " --scenario " + shell_quoted(options.scenario.scenario_file);
  for (const auto& setting : options.scenario.settings) record.command += " --set " + shell_quoted(setting);
}

// Placement, memory and every algorithm's motion settings, before any trial.
void check_plan_before_trials(const sim::Scenario& scenario, const evaluators::ComparisonPlan& plan, int threads) {
  check_before_trials(scenario, plan.distributions, threads,
                      static_cast<std::int64_t>(plan.distributions.size() * plan.algorithms.size()) * plan.runs);
  for (const auto& algorithm : plan.algorithms) sim::check_motion(scenario, algorithm.strategy, algorithm.strategy_file);
}

int run_compare(const CompareOptions& options) {
  namespace fs = std::filesystem;
  // Everything is read and checked before any trial runs or anything is written.
  evaluators::ComparisonPlan plan;
  evaluators::ComparisonRecord record;
  const bool resuming = !options.resume.empty();
  const std::string out = resuming ? options.resume : options.out;
  if (!resuming) {
    if (out.empty()) throw InputError("--out DIR is required (or --resume DIR to finish an interrupted comparison)");
    plan_from_options(options, plan, record);
    check_output_directory(out, options.force);
    check_plan_before_trials(record.scenario, plan, options.threads);
  } else if (!fs::is_directory(out)) {
    throw InputError("--resume " + out + ": no such directory");
  }
  const RunLock lock(out, "forage compare " + std::string(resuming ? "--resume " : "--out ") + out, !resuming);
  set_interrupt_hint("forage: the finished trials are saved. Continue with: forage compare --resume " + shell_quoted(out) + "\n");
  const auto outcome = evaluators::run_comparison_directory(
      out, plan, record, resuming, options.threads,
      [&](const evaluators::ComparisonPlan& read, const evaluators::ComparisonRecord& read_record) {
        check_plan_before_trials(read_record.scenario, read, options.threads);
      });
  if (outcome.interrupted) {
    fmt::print(stderr, "forage: interrupted; {} of {} trials are saved in {}.\nContinue with: forage compare --resume {}\n",
               outcome.finished_trials, outcome.trials,
               (fs::path(out) / evaluators::kFinishedTrialsFile).string(), shell_quoted(out));
    return 130;
  }
  fmt::print("{}\n", evaluators::comparison_tables(plan, outcome.statistics, outcome.share));
  fmt::print("{} trials ({:.1f} simulated hours) in {:.1f} s on {} workers; wrote {} files, see {}\n", outcome.trials,
             static_cast<double>(outcome.trials) * record.scenario.duration / 3600.0, outcome.seconds, outcome.workers,
             outcome.written.size(), (fs::path(out) / "report.md").string());
  return 0;
}

}  // namespace

void add_compare_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<CompareOptions>();
  auto* command = app.add_subcommand(
      "compare", "Compare ADMA, the CPFA sets and DDSA on every distribution: statistics, box plots, report");
  command->add_option("--out,-o", options->out,
                                  "Output directory (created; an existing non-empty one needs --force)");
  command
      ->add_option("--resume", options->resume,
                   "Finish the interrupted comparison in DIR (its plan is read from DIR; other options are refused)")
      ->type_name("DIR");
  command->add_option("--distributions", options->distributions,
                      "Distributions, separated by commas or spaces (default: uniform,clustered,powerlaw,jumble,mystery)")
      ->delimiter(',')
      ->type_name("LIST");
  command->add_option("--algorithms", options->algorithms,
                      "Comma-separated strategies, each a name in the strategy library, a strategy file or a directory "
                      "(every strategy file in it), mixed freely; labelled by each file's name:, with a sub-library's name "
                      "in front when found through it (evolved/CPFA_u) (default: "
                      "ADMA,CPFA_u,CPFA_c,CPFA_p,CPFA_j,CPFA_m,DDSA)")
      ->type_name("LIST");
  command->add_option("--runs,-n", options->runs, "Runs per algorithm per distribution")
      ->capture_default_str()
      ->check(CLI::Range(2, 1000000));
  add_seed_option(*command, options->seed);
  add_threads_option(*command, options->threads);
  add_scenario_options(*command, options->scenario);
  command->add_flag("--force", options->force, "Write into an existing non-empty output directory");
  // A resumed comparison is the one its directory planned: nothing else may change.
  for (const char* name : {"--out", "--distributions", "--algorithms", "--runs", "--seed", "--scenario", "--set", "--force"})
    command->get_option("--resume")->excludes(command->get_option(name));
  command->callback([options, &action] { action = [options] { return run_compare(*options); }; });
}

}  // namespace forage::tools
