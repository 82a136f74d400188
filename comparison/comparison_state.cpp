// The resumable state of an unfinished comparison (forage compare --resume DIR).
#include "comparison/comparison_state.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/csv.hpp"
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
  // scenario_to_yaml's "key: value" lines, values as the exact text it wrote.
  Json json = Json::object();
  std::istringstream lines(sim::scenario_to_yaml(scenario));
  for (std::string line; std::getline(lines, line);) {
    const auto colon = line.find(": ");
    if (colon != std::string::npos) json[line.substr(0, colon)] = line.substr(colon + 2);
  }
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

constexpr const char* kTrialsHeader =
    "index,seed,resources_delivered,deliveries_per_minute,collisions,pheromones_laid,site_fidelity_returns,"
    "distance_driven,uniform_strategy_choices,clustered_strategy_choices,initially_isolated_resources,"
    "initial_resources,placed_distribution,delivery_hash,delivered_by_minute";

template <typename Number>
bool parse_number(const std::string& text, Number& value) {
  const auto [last, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && last == text.data() + text.size();
}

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
  std::string text = std::string(kTrialsHeader) + "\n";
  for (std::size_t i = 0; i < finished.done.size(); ++i) {
    if (!finished.done[i]) continue;
    const sim::RunResult& r = finished.results[i];
    // "{}" of a double is the shortest text that reads back to the same bits.
    // The cumulative deliveries minute by minute, space-separated.
    text += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", i, seeds[i], r.resources_delivered,
                        r.deliveries_per_minute, r.collisions, r.pheromones_laid, r.site_fidelity_returns,
                        r.distance_driven, r.uniform_strategy_choices, r.clustered_strategy_choices,
                        r.initially_isolated_resources, r.initial_resources, r.placed_distribution, r.delivery_hash,
                        fmt::join(r.delivered_by_minute, " "));
  }
  // Only forage writes this file: the hash of the lines above it makes an
  // edit (or a damaged block) refused on --resume instead of reported.
  return with_rows_hash(text);
}

// What is wrong with a finished trial's numbers (empty when nothing): forage
// writes them, so anything out of range means the file was damaged.
static std::string implausible_result(const sim::RunResult& r) {
  if (r.initial_resources < 0 || r.resources_delivered < 0 || r.resources_delivered > r.initial_resources)
    return "resources_delivered must be from 0 to initial_resources";
  if (r.initially_isolated_resources < 0 || r.initially_isolated_resources > r.initial_resources)
    return "initially_isolated_resources must be from 0 to initial_resources";
  if (r.collisions < 0 || r.pheromones_laid < 0 || r.site_fidelity_returns < 0 || r.uniform_strategy_choices < 0 ||
      r.clustered_strategy_choices < 0)
    return "a count is negative";
  if (!std::isfinite(r.deliveries_per_minute) || r.deliveries_per_minute < 0 ||
      (r.deliveries_per_minute == 0) != (r.resources_delivered == 0))
    return "deliveries_per_minute must be finite, >= 0, and 0 exactly when nothing was delivered";
  if (!std::isfinite(r.distance_driven) || r.distance_driven < 0) return "distance_driven must be finite and >= 0";
  if (r.delivered_by_minute.empty()) return "delivered_by_minute is empty (a trial records at least one minute)";
  for (std::size_t m = 0; m < r.delivered_by_minute.size(); ++m)
    if (r.delivered_by_minute[m] < (m == 0 ? 0 : r.delivered_by_minute[m - 1]))
      return "delivered_by_minute must be cumulative: whole numbers from 0 that never decrease";
  if (r.delivered_by_minute.back() != r.resources_delivered)
    return fmt::format("delivered_by_minute ends at {}, not at resources_delivered = {}", r.delivered_by_minute.back(),
                       r.resources_delivered);
  return "";
}

FinishedTrials parse_finished_trials(const std::string& whole_text, const std::string& source,
                                     const ComparisonPlan& plan) {
  std::string text;
  const RowsHash hash = check_rows_hash(whole_text, &text);
  if (hash != RowsHash::matches)
    throw_input_error(source, static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1,
                      hash == RowsHash::missing
                          ? "no '# rows xxh64:...' line at its end: the file is cut short, edited or older than this "
                            "forage; nothing was changed (start the comparison over with forage compare --force)"
                          : "the rows do not match their hash: the file was edited or damaged; nothing was changed "
                            "(start the comparison over with forage compare --force)");
  const TrialSeeds seeds(plan);
  FinishedTrials finished;
  finished.results.assign(seeds.count(), {});
  finished.done.assign(seeds.count(), 0);
  std::istringstream lines(text);
  std::string line;
  int number = 1;
  if (!std::getline(lines, line) || line != kTrialsHeader)
    throw_input_error(source, 1, "not a forage finished-trials file (unexpected header)");
  while (std::getline(lines, line)) {
    ++number;
    const std::vector<std::string> fields = csv_fields(line);  // the last is empty for a run without minutes
    const auto bad = [&](const std::string& what) { throw_input_error(source, number, what); };
    if (fields.size() != 15) bad("expected 15 fields");
    std::size_t index = 0;
    std::uint64_t seed = 0;
    sim::RunResult r;
    if (!parse_number(fields[0], index) || index >= seeds.count()) bad("the trial index is not a trial of the plan");
    if (!parse_number(fields[1], seed) || seed != seeds[index]) bad("the seed is not the plan's seed for this trial");
    if (finished.done[index]) bad("the trial is listed twice");
    const bool numbers = parse_number(fields[2], r.resources_delivered) && parse_number(fields[3], r.deliveries_per_minute) &&
                         parse_number(fields[4], r.collisions) && parse_number(fields[5], r.pheromones_laid) &&
                         parse_number(fields[6], r.site_fidelity_returns) && parse_number(fields[7], r.distance_driven) &&
                         parse_number(fields[8], r.uniform_strategy_choices) &&
                         parse_number(fields[9], r.clustered_strategy_choices) &&
                         parse_number(fields[10], r.initially_isolated_resources) &&
                         parse_number(fields[11], r.initial_resources) && parse_number(fields[13], r.delivery_hash);
    if (!numbers) bad("a field is not a number");
    std::istringstream minutes(fields[14]);
    for (std::string value; minutes >> value;) {
      int delivered = 0;
      if (!parse_number(value, delivered)) bad("delivered_by_minute must be whole numbers separated by spaces");
      r.delivered_by_minute.push_back(delivered);
    }
    r.placed_distribution = nullptr;
    for (const auto basic : {sim::BasicDistribution::uniform, sim::BasicDistribution::clustered, sim::BasicDistribution::powerlaw})
      if (fields[12] == sim::basic_distribution_name(basic)) r.placed_distribution = sim::basic_distribution_name(basic);
    if (!r.placed_distribution) bad("placed_distribution must be uniform, clustered or powerlaw");
    if (const std::string problem = implausible_result(r); !problem.empty()) bad(problem);
    finished.results[index] = r;
    finished.done[index] = 1;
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
