// forage fidelity: forage against ARGoS cell by cell (strategy x distribution), table and picture.
#include "experiments/fidelity.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "analysis/plots.hpp"
#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/input_error.hpp"
#include "core/yaml_reader.hpp"
#include "evaluators/strategy_evaluation.hpp"

namespace forage::evaluators {

namespace {

constexpr const char* kArgosHeader =
    "cell,algorithm,distribution,scenario,layout,seed,resources_delivered,argos_seconds";
// Before the layout column: every run on its plugin's own placement.
constexpr const char* kHeaderWithoutLayout = "cell,algorithm,distribution,scenario,seed,resources_delivered,argos_seconds";
constexpr const char* kHeaderWithoutScenario = "cell,algorithm,distribution,seed,resources_delivered,argos_seconds";
constexpr const char* kDefaultScenario = "default";

double parse_number(const std::string& text, const std::string& path, int line, const char* column) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
    throw_input_error(path, line, fmt::format("column {}: expected a number, got '{}'", column, text));
  return value;
}

std::uint64_t parse_seed(const std::string& text, const std::string& path, int line) {
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || text.empty())
    throw_input_error(path, line, fmt::format("column seed: expected a whole number, got '{}'", text));
  return value;
}

std::string format_number(double value, int decimals) {
  return std::isnan(value) ? std::string("n/a") : fmt::format("{:.{}f}", value, decimals);
}

std::string mean_sd_ci(const analysis::Summary& s) {
  if (s.count < 2) return fmt::format("{:.1f} (n {})", s.mean, s.count);
  return fmt::format("{:.1f} (SD {:.1f}, CI [{:.1f}, {:.1f}], n {})", s.mean, s.sd, s.ci95_low, s.ci95_high, s.count);
}

std::vector<std::string> provenance_lines(const FidelityProvenance& p) {
  return {
      fmt::format("forage {} (commit {})", p.forage_version, p.forage_commit),
      fmt::format("ARGoS scores: {}", p.argos_csv),
      "Scenarios: each cell's, from the CSV's scenario column (default: params/scenario.yaml; otherwise its "
      "settings on top of it)",
      fmt::format("forage: {} trials per cell, seeds derive_seed({}, 0..{}) as forage evaluate --seed {}",
                  p.forage_trials, p.forage_seed, p.forage_trials - 1, p.forage_seed),
  };
}

// Orders scenarios: the default first, then by swarm size, duration and column text.
std::tuple<bool, int, double, std::string> scenario_rank(const ArgosCell& cell) {
  return {cell.scenario_column != kDefaultScenario, cell.scenario.robots, cell.scenario.duration, cell.scenario_column};
}

// The scenario column's settings, checked for what a CSV field and forage can hold.
std::vector<std::string> scenario_settings(const std::string& column, const std::string& where) {
  std::vector<std::string> settings;
  std::istringstream words(column);
  for (std::string word; words >> word;) {
    if (word.find('=') == std::string::npos || word.front() == '=')
      throw InputError(fmt::format("{}: scenario '{}': '{}' is not KEY=VALUE (expected 'default' or settings such as "
                                   "'robots=48 duration=1800')",
                                   where, column, word));
    settings.push_back(word);
  }
  if (settings.empty())
    throw InputError(fmt::format("{}: the scenario column is empty (expected 'default' or settings such as "
                                 "'robots=48 duration=1800')",
                                 where));
  return settings;
}

}  // namespace

sim::Scenario scenario_of_column(const std::string& column, const std::string& where) {
  if (column == kDefaultScenario) return sim::default_scenario();
  std::string file;
  std::vector<std::string> settings;
  for (auto& setting : scenario_settings(column, where)) {
    if (setting.rfind("scenario=", 0) == 0)
      file = setting.substr(9);
    else
      settings.push_back(std::move(setting));
  }
  try {
    Overrides overrides(settings);
    auto scenario = sim::load_scenario(file, &overrides);
    overrides.reject_unused(sim::scenario_keys());
    return scenario;
  } catch (const InputError& error) {
    throw InputError(fmt::format("{}: scenario '{}': {}", where, column, error.what()));
  }
}

const char* layout_name(ArgosLayout layout) { return layout == ArgosLayout::forage ? "forage" : "own"; }

namespace {

ArgosLayout parse_layout(const std::string& text, const std::string& path, int line) {
  if (text == "own") return ArgosLayout::own;
  if (text == "forage") return ArgosLayout::forage;
  throw_input_error(path, line,
                    fmt::format("column layout: '{}' is not a layout; expected 'own' (the plugin placed the "
                                "resources) or 'forage' (the run started from forage's trial of its seed)",
                                text));
}

}  // namespace

std::vector<ArgosRun> read_argos_runs(const std::string& path) {
  std::istringstream text(read_whole_file(path));
  std::vector<ArgosRun> runs;
  std::set<std::tuple<std::string, ArgosLayout, std::string, std::uint64_t>> seen;
  std::map<std::string, std::pair<std::string, std::string>> cell_kind;
  std::map<std::string, int> scenarios_checked;  // column -> line of its first run
  std::string line;
  int number = 0;
  bool header = false;
  std::size_t columns = 8;  // 7 without the layout column
  while (std::getline(text, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line == kHeaderWithoutScenario)
        throw_input_error(path, number,
                          fmt::format("this CSV has no scenario column, so its runs cannot be matched to the scenario "
                                      "they ran; expected the header '{}' (add the column after distribution: "
                                      "'default' for runs of the default scenario, otherwise the --set settings "
                                      "run_cells.py was given, e.g. 'robots=48 duration=1800')",
                                      kArgosHeader));
      if (line != kArgosHeader && line != kHeaderWithoutLayout)
        throw_input_error(path, number, fmt::format("expected the header '{}'", kArgosHeader));
      columns = line == kArgosHeader ? 8 : 7;
      header = true;
      continue;
    }
    auto fields = csv_fields(line);
    if (fields.size() != columns)
      throw_input_error(path, number, fmt::format("expected {} comma-separated columns ({}), got {}", columns,
                                                  columns == 8 ? kArgosHeader : kHeaderWithoutLayout, fields.size()));
    if (columns == 7) fields.insert(fields.begin() + 4, "own");
    for (int column = 0; column < 4; ++column)
      if (fields[static_cast<std::size_t>(column)].empty())
        throw_input_error(path, number, fmt::format("column {} is empty", column + 1));
    ArgosRun run{fields[0],
                 fields[1],
                 fields[2],
                 fields[3],
                 parse_layout(fields[4], path, number),
                 parse_seed(fields[5], path, number),
                 parse_number(fields[6], path, number, "resources_delivered"),
                 fields[7].empty() ? std::numeric_limits<double>::quiet_NaN()
                                   : parse_number(fields[7], path, number, "argos_seconds")};
    if (scenarios_checked.emplace(run.scenario, number).second)
      scenario_of_column(run.scenario, fmt::format("{}:{}", path, number));
    const auto kind = cell_kind.emplace(run.cell, std::make_pair(run.algorithm, run.distribution)).first->second;
    if (kind != std::make_pair(run.algorithm, run.distribution))
      throw_input_error(path, number, fmt::format("cell '{}' was {} on {} above, here {} on {}", run.cell, kind.first,
                                                  kind.second, run.algorithm, run.distribution));
    if (!seen.emplace(run.scenario, run.layout, run.cell, run.seed).second)
      throw_input_error(path, number,
                        fmt::format("cell '{}' has seed {} twice in scenario '{}'{}", run.cell, run.seed, run.scenario,
                                    run.layout == ArgosLayout::own ? "" : " on forage's layouts"));
    runs.push_back(std::move(run));
  }
  if (!header) throw_input_error(path, 0, fmt::format("empty: expected the header '{}' and one row per run", kArgosHeader));
  if (runs.empty()) throw_input_error(path, 0, "no runs after the header");
  return runs;
}

std::vector<ArgosCell> group_cells(const std::vector<ArgosRun>& runs, const std::string& path) {
  std::vector<ArgosCell> cells;
  std::map<std::tuple<std::string, ArgosLayout, std::string>, std::size_t> index;  // (scenario, layout, cell)
  for (const auto& run : runs) {
    auto [it, added] = index.emplace(std::make_tuple(run.scenario, run.layout, run.cell), cells.size());
    if (added)
      cells.push_back({run.cell, run.algorithm, run.distribution, run.scenario,
                       scenario_of_column(run.scenario, path), {}, {}, run.layout});
    auto& cell = cells[it->second];
    cell.seeds.push_back(run.seed);
    cell.delivered.push_back(run.resources_delivered);
  }
  const auto& names = sim::distribution_names();
  const auto rank = [&](const ArgosCell& cell) {
    const auto at = std::find(names.begin(), names.end(), cell.distribution);
    return std::make_tuple(scenario_rank(cell), cell.layout, at - names.begin(), cell.algorithm, cell.cell);
  };
  std::stable_sort(cells.begin(), cells.end(), [&](const ArgosCell& a, const ArgosCell& b) { return rank(a) < rank(b); });
  return cells;
}

namespace {

std::vector<std::uint64_t> shared_layout_seeds(const std::vector<std::uint64_t>& argos_seeds) {
  std::vector<std::uint64_t> seeds;
  for (const std::uint64_t argos_seed : argos_seeds) seeds.push_back(trial_seeds(argos_seed, 1).front());
  return seeds;
}

// The summaries, the ratio with its interval, the test and the verdict of a
// cell whose ARGoS and forage values are in.
void compare_cell(FidelityCell& cell, std::uint64_t seed) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  cell.argos_summary = analysis::summarise(cell.argos);
  cell.forage_summary = analysis::summarise(cell.forage);
  cell.ratio = cell.forage_summary.mean / cell.argos_summary.mean;
  const bool enough = cell.argos.size() >= 2 && cell.forage.size() >= 2;
  if (cell.layout == ArgosLayout::forage) {
    cell.ratio_ci95 = analysis::paired_ratio_of_means(cell.forage, cell.argos, seed).ci95;
    cell.p = enough ? analysis::paired_t_test(cell.forage, cell.argos).p_two_tailed : nan;
  } else {
    cell.ratio_ci95 = {cell.forage_summary.mean / cell.argos_summary.ci95_high,
                       cell.forage_summary.mean / cell.argos_summary.ci95_low};
    if (!std::isfinite(cell.ratio_ci95.low) || !std::isfinite(cell.ratio_ci95.high) || cell.argos_summary.ci95_low <= 0)
      cell.ratio_ci95 = {cell.ratio, cell.ratio};
    cell.p = enough ? analysis::welch_t_test(cell.forage, cell.argos).p_two_tailed : nan;
  }
  cell.within_tolerance = std::isfinite(cell.ratio) && std::abs(cell.ratio - 1.0) <= kFidelityTolerance;
}

const char* test_name(const FidelityCell& cell) { return cell.layout == ArgosLayout::forage ? "paired t" : "Welch"; }

// The trials' seeds, in order, space-separated.
std::string seeds_text(const std::vector<TrialTask>& tasks) {
  std::string seeds;
  for (const auto& task : tasks) seeds += fmt::format("{}{}", seeds.empty() ? "" : " ", task.seed);
  return seeds;
}

// What a cell's forage trials depend on besides the build: said in full, kept as its hash.
std::string cell_key(const FidelityInput& input, const std::string& seeds) {
  const std::string what = fmt::format("{}\n{}\n{}\n{}\n{}\n{}\n{}", input.argos.cell, input.strategy.name,
                                       fmt::join(input.strategy_hashes, " "), sim::distribution_name(input.distribution),
                                       sim::scenario_to_yaml(input.argos.scenario), layout_name(input.argos.layout), seeds);
  return input.argos.cell + " " + content_hash(what);
}

std::vector<double> delivered_by(const std::vector<TrialTask>& tasks, TrialRunner& runner, const sim::Scenario& scenario,
                                 const std::function<void()>& on_trial_done) {
  std::vector<double> delivered;
  for (const auto& result : runner.run(scenario, tasks, on_trial_done))
    delivered.push_back(static_cast<double>(result.resources_delivered));
  return delivered;
}

}  // namespace

std::vector<FidelityCell> compare_with_argos(const std::vector<FidelityInput>& inputs, int trials,
                                             std::uint64_t seed, TrialRunner& runner,
                                             const std::function<void()>& on_trial_done, FidelityTrials* kept) {
  std::vector<FidelityCell> cells;
  for (const auto& input : inputs) {
    const bool paired = input.argos.layout == ArgosLayout::forage;
    // Shared layouts: per ARGoS seed S, the trial whose placement that run started from.
    std::vector<TrialTask> tasks;
    for (const std::uint64_t trial_seed : paired ? shared_layout_seeds(input.argos.seeds) : trial_seeds(seed, trials))
      tasks.push_back({&input.strategy.strategy, input.distribution, trial_seed});
    const std::string seeds = seeds_text(tasks);
    const std::string key = cell_key(input, seeds);
    const std::vector<double>* found = kept ? kept->find(key) : nullptr;
    FidelityCell cell;
    if (found && found->size() == tasks.size()) {
      cell.forage = *found;
      for (std::size_t t = 0; t < tasks.size() && on_trial_done; ++t) on_trial_done();
    } else {
      cell.forage = delivered_by(tasks, runner, input.argos.scenario, on_trial_done);
      if (kept) kept->keep({key, input.argos.scenario_column, input.strategy.name, seeds, cell.forage});
    }
    cell.cell = input.argos.cell;
    cell.strategy = input.strategy.name;
    cell.distribution = sim::distribution_name(input.distribution);
    cell.scenario = input.argos.scenario_column;
    cell.layout = input.argos.layout;
    cell.robots = input.argos.scenario.robots;
    cell.duration = input.argos.scenario.duration;
    cell.argos_seeds = input.argos.seeds;
    cell.argos = input.argos.delivered;
    compare_cell(cell, seed);
    cells.push_back(std::move(cell));
  }
  return cells;
}

namespace {

constexpr const char* kTrialsHeader = "cell_key,forage_build,scenario,strategy,trial_seeds,resources_delivered";
constexpr std::size_t kTrialsFields = 6;

std::vector<double> read_delivered(const std::string& field, const std::string& where) {
  std::vector<double> delivered;
  std::istringstream words(field);
  for (std::string word; words >> word;) {
    long long count = 0;
    const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), count);
    if (error != std::errc() || end != word.data() + word.size() || count < 0)
      throw InputError(fmt::format("{}: resources_delivered: expected whole numbers of resources, got '{}'", where, word));
    delivered.push_back(static_cast<double>(count));
  }
  return delivered;
}

}  // namespace

FidelityTrials::FidelityTrials(std::string path, std::string forage_version, std::string build)
    : path_(std::move(path)), version_(std::move(forage_version)), build_(std::move(build)) {
  if (!std::filesystem::exists(path_)) return;
  const std::string text = read_whole_file(path_);
  std::string body;
  if (check_rows_hash(text, &body) != RowsHash::matches)
    throw InputError(fmt::format("{}: its last line is not the hash of its rows: the file was edited or cut; remove it "
                                 "to run every cell again", path_));
  std::istringstream lines(body);
  int number = 0;
  bool header = false;
  for (std::string line; std::getline(lines, line);) {
    ++number;
    if (line.empty() || line.front() == '#') continue;
    const std::string where = fmt::format("{}:{}", path_, number);
    if (!header) {
      if (line != kTrialsHeader) throw InputError(fmt::format("{}: expected the header '{}'", where, kTrialsHeader));
      header = true;
      continue;
    }
    const auto fields = csv_fields(line);
    if (fields.size() != kTrialsFields)
      throw InputError(fmt::format("{}: expected {} fields ({}), got {}", where, kTrialsFields, kTrialsHeader, fields.size()));
    // Another build's trials are not this build's: they are dropped.
    if (fields[1] == build_)
      cells_.push_back({fields[0], fields[2], fields[3], fields[4], read_delivered(fields[5], where)});
  }
}

const std::vector<double>* FidelityTrials::find(const std::string& key) const {
  for (const auto& cell : cells_)
    if (cell.key == key) return ++reused_, &cell.delivered;
  return nullptr;
}

void FidelityTrials::keep(Cell cell) {
  cells_.push_back(std::move(cell));
  std::string text = fmt::format(
      "# forage fidelity: forage's trials of each cell compared so far (forage {}, build {}); the same command "
      "again reuses them\n{}\n",
      version_, build_, kTrialsHeader);
  for (const auto& kept : cells_)
    text += fmt::format("{},{},{},{},{},{}\n", kept.key, build_, kept.scenario, kept.strategy, kept.seeds,
                        fmt::join(kept.delivered, " "));
  write_file_atomically(path_, with_rows_hash(text));
}

std::string fidelity_csv(const std::vector<FidelityCell>& cells, const FidelityProvenance& provenance) {
  std::string csv;
  for (const auto& line : provenance_lines(provenance)) csv += "# " + line + "\n";
  csv +=
      "cell,strategy,distribution,scenario,layout,robots,duration,argos_n,argos_mean,argos_sd,argos_ci95_low,"
      "argos_ci95_high,argos_seeds,forage_n,forage_mean,forage_sd,forage_ci95_low,forage_ci95_high,ratio,"
      "ratio_ci95_low,ratio_ci95_high,test,p,within_10_percent\n";
  for (const auto& c : cells) {
    const auto& a = c.argos_summary;
    const auto& f = c.forage_summary;
    csv += fmt::format("{},{},{},{},{},{},{:g},{},{:.4f},{},{},{},{},{},{:.4f},{},{},{},{:.4f},{},{},{},{},{}\n", c.cell,
                       c.strategy, c.distribution, c.scenario, layout_name(c.layout), c.robots, c.duration, a.count,
                       a.mean, format_number(a.sd, 4), format_number(a.ci95_low, 4), format_number(a.ci95_high, 4),
                       describe_seeds(c.argos_seeds), f.count, f.mean, format_number(f.sd, 4),
                       format_number(f.ci95_low, 4), format_number(f.ci95_high, 4), c.ratio,
                       format_number(c.ratio_ci95.low, 4), format_number(c.ratio_ci95.high, 4), test_name(c),
                       std::isnan(c.p) ? std::string("n/a") : fmt::format("{:.6g}", c.p),
                       c.within_tolerance ? "yes" : "no");
  }
  return csv;
}

std::string fidelity_markdown(const std::vector<FidelityCell>& cells, const FidelityProvenance& provenance) {
  std::string md = "# forage against ARGoS\n\n";
  for (const auto& line : provenance_lines(provenance)) md += "- " + line + "\n";
  md += "\nResources delivered per run: mean (SD, 95% CI of the mean, runs). Within +-10%: |forage / ARGoS - 1| <= 0.10.\n\n";
  int within = 0;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const auto& c = cells[k];
    if (k == 0 || c.scenario != cells[k - 1].scenario || c.layout != cells[k - 1].layout) {
      md += fmt::format("\n### Scenario: {} ({} robots, {:g} s){}\n\n", c.scenario, c.robots, c.duration,
                        c.layout == ArgosLayout::forage
                            ? ", on the same layouts: ARGoS seed S started from the resources of forage "
                              "evaluate --seed S --trials 1, which forage runs again (paired t-test)"
                            : "");
      md += "| cell | ARGoS | ARGoS seeds | forage | forage / ARGoS (95% CI) | " + std::string(test_name(c)) +
            " p | within +-10% |\n";
      md += "| --- | --- | --- | --- | --- | --- | --- |\n";
    }
    within += c.within_tolerance ? 1 : 0;
    md += fmt::format("| {} | {} | {} | {} | {:.2f} [{:.2f}, {:.2f}] | {} | {} |\n", c.cell,
                      mean_sd_ci(c.argos_summary), describe_seeds(c.argos_seeds), mean_sd_ci(c.forage_summary),
                      c.ratio, c.ratio_ci95.low, c.ratio_ci95.high, analysis::format_p_value(c.p),
                      c.within_tolerance ? "yes" : "no");
  }
  md += fmt::format("\n{} of {} cells within +-10%.\n", within, cells.size());
  md += "\nThe default scenario (other scenarios are their settings on top of it):\n\n```yaml\n" +
        provenance.default_scenario_yaml + "```\n";
  return md;
}

namespace {

std::vector<std::string> scenario_words(const std::string& scenario) {
  std::vector<std::string> words;
  std::istringstream text(scenario == kDefaultScenario ? std::string() : scenario);
  for (std::string word; text >> word;) words.push_back(word);
  return words;
}

// The settings every cell's scenario has: said once in the picture's title, not under every box (a
// reference CSV with a few settings added to every row would otherwise give labels too long to fit).
std::set<std::string> shared_settings(const std::vector<FidelityCell>& cells) {
  if (cells.empty()) return {};
  const auto first = scenario_words(cells.front().scenario);
  std::set<std::string> shared(first.begin(), first.end());
  for (const auto& cell : cells) {
    const auto words = scenario_words(cell.scenario);
    const std::set<std::string> own(words.begin(), words.end());
    std::erase_if(shared, [&](const std::string& word) { return !own.contains(word); });
  }
  return shared;
}

}  // namespace

void fidelity_plot(const std::vector<FidelityCell>& cells, const FidelityProvenance& provenance,
                   const std::string& path_png) {
  std::vector<analysis::BoxGroup> groups;
  const bool one_scenario =
      std::all_of(cells.begin(), cells.end(), [&](const FidelityCell& c) { return c.scenario == cells.front().scenario; });
  const std::set<std::string> shared = shared_settings(cells);
  for (const auto& c : cells) {
    std::vector<std::string> own;
    for (const auto& word : scenario_words(c.scenario))
      if (!shared.contains(word)) own.push_back(word);
    const std::string scenario = own.empty() ? std::string(kDefaultScenario) : fmt::format("{}", fmt::join(own, " "));
    const std::string label = one_scenario ? c.cell : fmt::format("{} [{}]", c.cell, scenario);
    groups.push_back({label + " ARGoS", c.argos});
    groups.push_back({label + " forage", c.forage});
  }
  const int width = std::clamp(static_cast<int>(groups.size()) * 110 + 200, 1000, 20000);
  std::string title = fmt::format("Resources delivered: ARGoS against forage {} ({})", provenance.forage_version,
                                  provenance.forage_commit.substr(0, 12));
  if (!one_scenario && !shared.empty()) title += fmt::format("; every scenario with {}", fmt::join(shared, " "));
  analysis::box_plot(title, "resources delivered per run", groups, path_png, {}, {width, 800});
}

bool fidelity_swarm_size_plot(const std::vector<FidelityCell>& cells, const FidelityProvenance& provenance,
                              const std::string& path_png) {
  // Scenarios of the default arena: only robots and duration set.
  const auto swarm_only = [](const std::string& column) {
    if (column == kDefaultScenario) return true;
    std::istringstream words(column);
    for (std::string word; words >> word;)
      if (word.rfind("robots=", 0) != 0 && word.rfind("duration=", 0) != 0) return false;
    return true;
  };
  // A line per cell and layout; one measured at one size only would be a lone dot: it is left out.
  const auto line_name = [](const FidelityCell& c) {
    return c.layout == ArgosLayout::forage ? c.cell + " (same layouts)" : c.cell;
  };
  std::map<std::string, std::set<int>> sizes_of;
  std::vector<std::string> names;  // lines, in table order
  for (const auto& c : cells) {
    if (!swarm_only(c.scenario)) continue;
    const auto name = line_name(c);
    if (sizes_of[name].insert(c.robots).second && sizes_of[name].size() == 2) names.push_back(name);
  }
  std::set<int> sizes;
  for (const auto& name : names) sizes.insert(sizes_of[name].begin(), sizes_of[name].end());
  if (sizes.size() < 2) return false;
  const std::vector<int> robots(sizes.begin(), sizes.end());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<analysis::Series> series;
  for (const auto& name : names) {
    analysis::Series line{name, std::vector<double>(robots.size(), nan), std::vector<double>(robots.size(), nan),
                          std::vector<double>(robots.size(), nan)};
    for (const auto& c : cells) {
      if (line_name(c) != name || !swarm_only(c.scenario)) continue;
      const auto at = static_cast<std::size_t>(std::find(robots.begin(), robots.end(), c.robots) - robots.begin());
      line.values[at] = c.ratio;
      line.band_low[at] = c.ratio_ci95.low;
      line.band_high[at] = c.ratio_ci95.high;
    }
    series.push_back(std::move(line));
  }
  series.push_back({"-10%", std::vector<double>(robots.size(), 1 - kFidelityTolerance), {}, {}, true});
  series.push_back({"+10%", std::vector<double>(robots.size(), 1 + kFidelityTolerance), {}, {}, true});
  analysis::line_plot(fmt::format("forage / ARGoS by swarm size (forage {}, {})", provenance.forage_version,
                                  provenance.forage_commit.substr(0, 12)),
                      "robots", "forage / ARGoS (mean resources delivered; band: its 95% CI)",
                      std::vector<double>(robots.begin(), robots.end()), series, path_png, {}, {1100, 700});
  return true;
}

std::string describe_seeds(std::vector<std::uint64_t> seeds) {
  std::sort(seeds.begin(), seeds.end());
  std::string text;
  for (std::size_t i = 0; i < seeds.size();) {
    std::size_t j = i;
    while (j + 1 < seeds.size() && seeds[j + 1] == seeds[j] + 1) ++j;
    if (!text.empty()) text += ' ';
    text += j > i ? fmt::format("{}-{}", seeds[i], seeds[j]) : fmt::format("{}", seeds[i]);
    i = j + 1;
  }
  return text;
}

}  // namespace forage::evaluators
