// The resumable state of an unfinished comparison (forage compare --resume DIR).
#include "comparison/comparison_state.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "comparison/finished_trials.hpp"
#include "core/atomic_file.hpp"
#include "core/input_error.hpp"
#include "core/interruption.hpp"
#include "core/progress_bar.hpp"
#include "evaluators/backend.hpp"
#include "evaluators/strategy_evaluation.hpp"
#include "sim/placement.hpp"
#include "sim/strategy_library.hpp"

namespace forage::evaluators {

namespace {

using Json = nlohmann::json;

constexpr int kPlanFormat = 2;

Json scenario_json(const sim::Scenario& scenario) {
  // scenario_to_yaml's "key: value" lines, values as the exact text it wrote
  // (a quoted resources_file path unquoted, as the scenario reader takes it).
  Json json = Json::object();
  for (const auto& entry : YAML::Load(sim::scenario_to_yaml(scenario)))
    json[entry.first.Scalar()] = entry.second.Scalar();
  return json;
}

// A planned algorithm, read again from its files, which must still hold
// exactly what they held (their content hashes are in every output file).
ComparisonAlgorithm read_again(const Json& entry, const std::string& source) {
  const auto name = entry.at("name").get<std::string>();
  const auto path = entry.at("file").get<std::string>();
  const auto files = entry.at("files").get<std::vector<std::string>>();
  const auto hashes = entry.at("hashes").get<std::vector<std::string>>();
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
    throw InputError(fmt::format("{}: {} (the strategy file of {}) is gone; restore it, or start over with --force",
                                 source, path, name));
  const sim::FoundStrategy found = sim::load_found_strategy(path);
  for (std::size_t i = 0; i < std::max(files.size(), found.files.size()); ++i) {
    const bool same = i < files.size() && i < found.files.size() && files[i] == found.files[i] &&
                      i < hashes.size() && hashes[i] == found.hashes[i];
    if (!same)
      throw InputError(fmt::format("{}: {} changed since the comparison started (the files of {} are read again on "
                                   "resume and must hold what they held); restore it, or start over with --force",
                                   source, i < found.files.size() ? found.files[i] : files[i], name));
  }
  if (found.file.name != name)
    throw InputError(fmt::format("{}: {} now names its strategy '{}', not '{}'; restore it, or start over with --force",
                                 source, path, found.file.name, name));
  return {name, path, found.file.strategy, found.files, found.hashes};
}

}  // namespace

std::string comparison_plan_json(const ComparisonPlan& plan, const ComparisonRecord& record) {
  Json json;
  json["format"] = "forage compare plan";
  json["format_version"] = kPlanFormat;
  json["runs"] = plan.runs;
  json["seed"] = fmt::format("{}", plan.seed);
  for (const auto distribution : plan.distributions) json["distributions"].push_back(sim::distribution_name(distribution));
  for (const auto& algorithm : plan.algorithms)
    json["algorithms"].push_back({{"name", algorithm.name},
                                  {"file", algorithm.strategy_file},
                                  {"files", algorithm.files},
                                  {"hashes", algorithm.hashes}});
  json["scenario"] = scenario_json(record.scenario);
  json["scenario_source"] = record.scenario_source;
  json["settings"] = Json::array();
  for (const auto& [key, value] : record.settings) json["settings"].push_back({key, value});
  json["command"] = record.command;
  return json.dump(2) + "\n";
}

void parse_comparison_plan(const std::string& text, const std::string& source, ComparisonPlan& plan,
                           ComparisonRecord& record) {
  const auto refuse = [&](const std::string& what) -> void {
    throw InputError(fmt::format("{}: {} (not the plan of an unfinished forage compare?)", source, what));
  };
  Json json;
  try {
    json = Json::parse(text);
  } catch (const Json::exception& error) {
    refuse(fmt::format("unreadable: {}", error.what()));
  }
  try {
    if (json.at("format") != "forage compare plan" || json.at("format_version") != kPlanFormat)
      refuse("another format or format version");
    plan = {};
    plan.runs = json.at("runs").get<int>();
    const std::string seed = json.at("seed").get<std::string>();
    const auto [last, error] = std::from_chars(seed.data(), seed.data() + seed.size(), plan.seed);
    if (error != std::errc() || last != seed.data() + seed.size()) refuse("the seed is not a whole number");
    if (plan.runs < 2) refuse("fewer than 2 runs");
    for (const auto& name : json.at("distributions"))
      plan.distributions.push_back(sim::parse_distribution(name.get<std::string>(), source + ": distributions"));
    for (const auto& entry : json.at("algorithms")) {
      plan.algorithms.push_back(read_again(entry, source));
    }
    if (plan.distributions.empty() || plan.algorithms.empty()) refuse("no distributions or no algorithms");
    std::vector<std::string> assignments;
    for (const auto& [key, value] : json.at("scenario").items()) assignments.push_back(key + "=" + value.get<std::string>());
    Overrides overrides(assignments);
    record = {};
    record.scenario = sim::default_scenario(&overrides);
    overrides.reject_unused(sim::scenario_keys());
    record.scenario_source = json.at("scenario_source").get<std::string>();
    for (const auto& pair : json.at("settings"))
      record.settings.emplace_back(pair.at(0).get<std::string>(), pair.at(1).get<std::string>());
    record.command = json.at("command").get<std::string>();
  } catch (const Json::exception& error) {
    refuse(fmt::format("a field is missing or of the wrong type: {}", error.what()));
  }
}

namespace {

// The seed of every trial of `plan` by its index, without building the plan's
// runs (a plan of millions of trials is saved on a signal: it must be quick).
class TrialSeeds {
 public:
  explicit TrialSeeds(const ComparisonPlan& plan)
      : runs_(static_cast<std::size_t>(plan.runs)), algorithms_(plan.algorithms.size()) {
    for (const auto distribution : plan.distributions)
      seeds_.push_back(trial_seeds(distribution_seed(plan.seed, distribution), plan.runs));
  }
  std::size_t count() const { return seeds_.size() * algorithms_ * runs_; }
  std::uint64_t operator[](std::size_t index) const { return seeds_[index / (algorithms_ * runs_)][index % runs_]; }

 private:
  std::size_t runs_, algorithms_;
  std::vector<std::vector<std::uint64_t>> seeds_;
};

}  // namespace

std::string finished_trials_csv(const ComparisonPlan& plan, const FinishedTrials& finished) {
  const TrialSeeds seeds(plan);
  std::string lines;
  for (std::size_t i = 0; i < finished.done.size(); ++i)
    if (finished.done[i]) lines += finished_trial_line(i, seeds[i], finished.results[i]);
  return finished_trials_text(lines);
}

FinishedTrials parse_finished_trials(const std::string& text, const std::string& source, const ComparisonPlan& plan) {
  const TrialSeeds seeds(plan);
  FinishedTrials finished;
  finished.results.assign(seeds.count(), {});
  finished.done.assign(seeds.count(), 0);
  for (auto& row : parse_finished_trial_rows(text, source)) {
    if (row.index >= seeds.count()) throw_input_error(source, row.line, "the trial index is not a trial of the plan");
    if (row.seed != seeds[row.index]) throw_input_error(source, row.line, "the seed is not the plan's seed for this trial");
    if (finished.done[row.index]) throw_input_error(source, row.line, "the trial is listed twice");
    finished.results[row.index] = std::move(row.result);
    finished.done[row.index] = 1;
  }
  return finished;
}

ComparisonDirectoryOutcome run_comparison_directory(
    const std::string& directory, ComparisonPlan& plan, ComparisonRecord& record, bool resuming, int threads,
    const std::function<void(const ComparisonPlan&, const ComparisonRecord&)>& check) {
  namespace fs = std::filesystem;
  const fs::path plan_path = fs::path(directory) / kComparisonPlanFile;
  const fs::path trials_path = fs::path(directory) / kFinishedTrialsFile;
  FinishedTrials finished;
  if (resuming) {
    if (!fs::exists(plan_path))
      throw InputError("--resume " + directory + ": no unfinished comparison in it (no " +
                       std::string(kComparisonPlanFile) + "; a finished one has its report.md)");
    parse_comparison_plan(read_whole_file(plan_path.string()), plan_path.string(), plan, record);
    if (check) check(plan, record);
    if (fs::exists(trials_path))
      finished = parse_finished_trials(read_whole_file(trials_path.string()), trials_path.string(), plan);
  } else {
    fs::create_directories(directory);
    fs::remove(trials_path);  // --force over an unfinished comparison starts it over
    write_file_atomically(plan_path.string(), comparison_plan_json(plan, record));
  }

  ComparisonDirectoryOutcome outcome;
  const auto runner = make_trial_runner(threads);
  outcome.workers = runner->workers();
  outcome.trials = static_cast<std::int64_t>(plan.distributions.size() * plan.algorithms.size()) * plan.runs;
  const auto start = std::chrono::steady_clock::now();
  ProgressBar progress(fmt::format("compare ({} trials)", outcome.trials), outcome.trials);
  for (std::size_t i = 0; i < finished.count(); ++i) progress.advance();
  const auto save = [&](const FinishedTrials& so_far) {
    write_file_atomically(trials_path.string(), finished_trials_csv(plan, so_far));
  };
  ComparisonResults results;
  try {
    results = run_comparison(record.scenario, plan, *runner, [&] { progress.advance(); }, &finished, save);
  } catch (const Interrupted&) {
    progress.finish();
    outcome.interrupted = true;
    outcome.finished_trials = finished.count();
    return outcome;
  }
  progress.finish();
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.finished_trials = static_cast<std::size_t>(outcome.trials);
  outcome.statistics = compare_statistics(plan, results);
  outcome.share = strategy_share(plan, results);
  outcome.written = write_comparison_report(directory, plan, results, outcome.statistics, outcome.share, record);
  // Complete: what an uninterrupted comparison leaves, and nothing else.
  fs::remove(trials_path);
  fs::remove(plan_path);
  return outcome;
}

}  // namespace forage::evaluators
