// forage compare --out DIR: the published comparison (docs/model.md section 8) in one
// command: every algorithm on every distribution, statistics against ADMA,
// box plots, ADMA's strategy share and a one-page report.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/input_error.hpp"
#include "core/progress_bar.hpp"
#include "evaluators/backend.hpp"
#include "evaluators/comparison.hpp"
#include "evaluators/comparison_report.hpp"
#include "tools/commands.hpp"
#include "tools/common_options.hpp"

namespace forage::tools {

namespace {

struct CompareOptions {
  std::string out;
  std::string distributions;  // comma-separated; empty: every distribution
  std::string algorithms;     // comma-separated; empty: every algorithm
  int runs = 100;
  std::uint64_t seed = 1;
  int threads = 0;
  ScenarioOptions scenario;
  bool force = false;
  bool resume = false;
};

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ",") + name;
  return text;
}

std::string quoted(const std::string& word) {
  if (!word.empty() && word.find_first_of(" \t'\"\\$`*?;&|<>()") == std::string::npos) return word;
  std::string text = "'";
  for (const char c : word) text += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return text + "'";
}

// Refuses an output directory that cannot be used, before any work is done.
void check_output_directory(const std::string& out, bool force) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path path(out);
  if (fs::exists(path, error)) {
    if (!fs::is_directory(path, error)) throw InputError("--out " + out + ": exists and is not a directory");
    if (!force && !fs::is_empty(path, error))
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

// --resume: what an earlier `forage compare` left in --out. Its trials are not
// kept (a comparison takes minutes where an evolution takes hours), so an
// interrupted one is run again; a complete one of the same command is kept.
enum class EarlierComparison { none, interrupted, complete };

EarlierComparison earlier_comparison(const std::string& out, const std::string& command) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (!fs::is_directory(out, error) || fs::is_empty(out, error)) return EarlierComparison::none;
  const auto known = evaluators::all_comparison_file_names();
  std::vector<fs::path> temporaries;
  for (const auto& entry : fs::directory_iterator(out)) {
    std::string name = entry.path().filename().string();
    // write_file_atomically's temporary ("NAME.tmp.PID"), left by a killed run.
    const auto temporary = name.find(".tmp.");
    if (temporary != std::string::npos) {
      name.erase(temporary);
      temporaries.push_back(entry.path());
    }
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw InputError(fmt::format("--resume {}: holds {}, which forage compare does not write, so it is not a "
                                   "comparison directory; nothing was changed (use another --out)",
                                   out, entry.path().filename().string()));
  }
  const fs::path summary = fs::path(out) / "summary.json";
  if (!fs::exists(fs::path(out) / "report.md")) {
    for (const auto& path : temporaries) fs::remove(path);
    return EarlierComparison::interrupted;
  }
  // report.md is written last: the set is complete. Of this comparison?
  std::string recorded;
  try {
    recorded = nlohmann::json::parse(read_whole_file(summary.string())).at("command").get<std::string>();
  } catch (const std::exception&) {
    throw InputError(fmt::format("--resume {}: holds report.md but no readable summary.json; nothing was changed "
                                 "(use --force to overwrite it, or another --out)",
                                 out));
  }
  if (recorded != command)
    throw InputError(fmt::format("--resume {}: holds the complete comparison `{}`, not this one; nothing was "
                                 "changed (use --force to overwrite it, or another --out)",
                                 out, recorded));
  return EarlierComparison::complete;
}

int run_compare(const CompareOptions& options) {
  // Everything is read and checked before any trial runs or anything is written.
  const auto found = sim::find_strategy_list(
      options.algorithms.empty() ? evaluators::kDefaultComparisonAlgorithms : options.algorithms, params_directory(),
      "--algorithms");
  const auto chosen_distributions =
      options.distributions.empty()
          ? sim::distribution_names()
          : evaluators::parse_name_list(options.distributions, sim::distribution_names(), "--distributions");

  Overrides overrides(options.scenario.settings);
  const auto scenario = load_scenario_options(options.scenario, overrides);
  overrides.reject_unused(sim::scenario_keys());

  evaluators::ComparisonPlan plan;
  plan.runs = options.runs;
  plan.seed = options.seed;
  for (const auto& name : chosen_distributions) plan.distributions.push_back(sim::parse_distribution(name, "--distributions"));
  std::vector<std::string> chosen_algorithms;
  for (const auto& strategy : found) {
    plan.algorithms.push_back(
        {strategy.file.name, strategy.path, strategy.file.strategy, strategy.files, strategy.hashes});
    chosen_algorithms.push_back(strategy.path);
  }
  evaluators::ComparisonRecord record;
  record.scenario_source = options.scenario.scenario_file;
  record.settings = overrides.entries();
  record.scenario = scenario;
  record.command = fmt::format("forage compare --out {} --distributions {} --algorithms {} --runs {} --seed {}",
                               quoted(options.out), joined(chosen_distributions), joined(chosen_algorithms),
                               plan.runs, plan.seed);
  if (!options.scenario.scenario_file.empty()) record.command += " --scenario " + quoted(options.scenario.scenario_file);
  for (const auto& setting : options.scenario.settings) record.command += " --set " + quoted(setting);
  const auto earlier = options.resume && !options.force ? earlier_comparison(options.out, record.command)
                                                         : EarlierComparison::none;
  if (earlier == EarlierComparison::complete) {
    fmt::print("{} already holds this comparison (report.md is written last); nothing to do\n", options.out);
    return 0;
  }
  if (earlier == EarlierComparison::interrupted)
    fmt::print("{} holds an interrupted comparison: running it again\n", options.out);
  check_output_directory(options.out, options.force || earlier == EarlierComparison::interrupted);

  std::filesystem::create_directories(options.out);
  const auto runner = evaluators::make_trial_runner(options.threads);
  const auto trials = static_cast<std::int64_t>(plan.distributions.size() * plan.algorithms.size()) * plan.runs;
  const auto start = std::chrono::steady_clock::now();
  ProgressBar progress(fmt::format("compare ({} trials)", trials), trials);
  const auto results = evaluators::run_comparison(scenario, plan, *runner, [&] { progress.advance(); });
  progress.finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const auto statistics = evaluators::compare_statistics(plan, results);
  const auto share = evaluators::strategy_share(plan, results);
  const auto written = evaluators::write_comparison_report(options.out, plan, results, statistics, share, record);

  fmt::print("{}\n", evaluators::comparison_tables(plan, statistics, share));
  fmt::print("{} trials ({:.1f} simulated hours) in {:.1f} s on {} workers; wrote {} files, see {}\n", trials,
             static_cast<double>(trials) * scenario.duration / 3600.0, seconds, runner->workers(), written.size(),
             (std::filesystem::path(options.out) / "report.md").string());
  return 0;
}

}  // namespace

void add_compare_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<CompareOptions>();
  auto* command = app.add_subcommand(
      "compare", "Compare ADMA, the CPFA sets and DDSA on every distribution: statistics, box plots, report");
  command->add_option("--out,-o", options->out, "Output directory (created; an existing non-empty one needs --force)")
      ->required();
  command->add_option("--distributions", options->distributions,
                      "Comma-separated distributions (default: uniform,clustered,powerlaw,jumble,mystery)")
      ->type_name("LIST");
  command->add_option("--algorithms", options->algorithms,
                      "Comma-separated strategies, each a name in the strategy library, a strategy file or a directory "
                      "(every strategy file in it), mixed freely; labelled by each file's name: (default: "
                      "ADMA,CPFA_u,CPFA_c,CPFA_p,CPFA_j,CPFA_m,DDSA)")
      ->type_name("LIST");
  command->add_option("--runs,-n", options->runs, "Runs per algorithm per distribution")
      ->capture_default_str()
      ->check(CLI::Range(2, 1000000));
  add_seed_option(*command, options->seed);
  add_threads_option(*command, options->threads);
  add_scenario_options(*command, options->scenario);
  command->add_flag("--force", options->force, "Write into an existing non-empty output directory");
  command->add_flag("--resume", options->resume,
                    "Finish the comparison in --out if an earlier one was interrupted (it runs again); keep it if it "
                    "is complete and of the same command (for job scripts that are submitted again)");
  command->callback([options, &action] { action = [options] { return run_compare(*options); }; });
}

}  // namespace forage::tools
