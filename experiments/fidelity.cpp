// forage fidelity: forage against ARGoS cell by cell (strategy x distribution), table and picture.
#include "experiments/fidelity.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include <fmt/format.h>

#include "analysis/plots.hpp"
#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/input_error.hpp"
#include "evaluators/strategy_evaluation.hpp"

namespace forage::evaluators {

namespace {

constexpr const char* kArgosHeader = "cell,algorithm,distribution,seed,resources_delivered,argos_seconds";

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
      fmt::format("Scenario: {}", p.scenario_name),
      fmt::format("forage: {} trials per cell, seeds derive_seed({}, 0..{}) as forage evaluate --seed {}",
                  p.forage_trials, p.forage_seed, p.forage_trials - 1, p.forage_seed),
  };
}

}  // namespace

std::vector<ArgosRun> read_argos_runs(const std::string& path) {
  std::istringstream text(read_whole_file(path));
  std::vector<ArgosRun> runs;
  std::set<std::pair<std::string, std::uint64_t>> seen;
  std::map<std::string, std::pair<std::string, std::string>> cell_kind;
  std::string line;
  int number = 0;
  bool header = false;
  while (std::getline(text, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line != kArgosHeader) throw_input_error(path, number, fmt::format("expected the header '{}'", kArgosHeader));
      header = true;
      continue;
    }
    const auto fields = csv_fields(line);
    if (fields.size() != 6)
      throw_input_error(path, number, fmt::format("expected 6 comma-separated columns ({}), got {}", kArgosHeader,
                                                  fields.size()));
    for (int column = 0; column < 3; ++column)
      if (fields[static_cast<std::size_t>(column)].empty())
        throw_input_error(path, number, fmt::format("column {} is empty", column + 1));
    ArgosRun run{fields[0], fields[1], fields[2], parse_seed(fields[3], path, number),
                 parse_number(fields[4], path, number, "resources_delivered"),
                 parse_number(fields[5], path, number, "argos_seconds")};
    const auto kind = cell_kind.emplace(run.cell, std::make_pair(run.algorithm, run.distribution)).first->second;
    if (kind != std::make_pair(run.algorithm, run.distribution))
      throw_input_error(path, number, fmt::format("cell '{}' was {} on {} above, here {} on {}", run.cell, kind.first,
                                                  kind.second, run.algorithm, run.distribution));
    if (!seen.emplace(run.cell, run.seed).second)
      throw_input_error(path, number, fmt::format("cell '{}' has seed {} twice", run.cell, run.seed));
    runs.push_back(std::move(run));
  }
  if (!header) throw_input_error(path, 0, fmt::format("empty: expected the header '{}' and one row per run", kArgosHeader));
  if (runs.empty()) throw_input_error(path, 0, "no runs after the header");
  return runs;
}

std::vector<ArgosCell> group_cells(const std::vector<ArgosRun>& runs) {
  std::vector<ArgosCell> cells;
  std::map<std::string, std::size_t> index;
  for (const auto& run : runs) {
    auto [it, added] = index.emplace(run.cell, cells.size());
    if (added) cells.push_back({run.cell, run.algorithm, run.distribution, {}, {}});
    auto& cell = cells[it->second];
    cell.seeds.push_back(run.seed);
    cell.delivered.push_back(run.resources_delivered);
  }
  const auto& names = sim::distribution_names();
  const auto rank = [&](const ArgosCell& cell) {
    const auto at = std::find(names.begin(), names.end(), cell.distribution);
    return std::make_tuple(at - names.begin(), cell.algorithm, cell.cell);
  };
  std::stable_sort(cells.begin(), cells.end(), [&](const ArgosCell& a, const ArgosCell& b) { return rank(a) < rank(b); });
  return cells;
}

std::vector<FidelityCell> compare_with_argos(const sim::Scenario& scenario, const std::vector<FidelityInput>& inputs,
                                             int trials, std::uint64_t seed, TrialRunner& runner,
                                             const std::function<void()>& on_trial_done) {
  std::vector<FidelityCell> cells;
  for (const auto& input : inputs) {
    const auto results = evaluate_strategy(scenario, input.strategy.strategy, input.distribution, trials, seed, runner,
                                           on_trial_done);
    FidelityCell cell;
    cell.cell = input.argos.cell;
    cell.strategy = input.strategy.name;
    cell.distribution = sim::distribution_name(input.distribution);
    cell.argos_seeds = input.argos.seeds;
    cell.argos = input.argos.delivered;
    for (const auto& result : results) cell.forage.push_back(static_cast<double>(result.resources_delivered));
    cell.argos_summary = analysis::summarise(cell.argos);
    cell.forage_summary = analysis::summarise(cell.forage);
    cell.ratio = cell.forage_summary.mean / cell.argos_summary.mean;
    cell.welch_p = (cell.argos.size() >= 2 && cell.forage.size() >= 2)
                       ? analysis::welch_t_test(cell.forage, cell.argos).p_two_tailed
                       : std::numeric_limits<double>::quiet_NaN();
    cell.within_tolerance = std::isfinite(cell.ratio) && std::abs(cell.ratio - 1.0) <= kFidelityTolerance;
    cells.push_back(std::move(cell));
  }
  return cells;
}

std::string fidelity_csv(const std::vector<FidelityCell>& cells, const FidelityProvenance& provenance) {
  std::string csv;
  for (const auto& line : provenance_lines(provenance)) csv += "# " + line + "\n";
  csv +=
      "cell,strategy,distribution,argos_n,argos_mean,argos_sd,argos_ci95_low,argos_ci95_high,argos_seeds,"
      "forage_n,forage_mean,forage_sd,forage_ci95_low,forage_ci95_high,ratio,welch_p,within_10_percent\n";
  for (const auto& c : cells) {
    const auto& a = c.argos_summary;
    const auto& f = c.forage_summary;
    csv += fmt::format("{},{},{},{},{:.4f},{},{},{},{},{},{:.4f},{},{},{},{:.4f},{},{}\n", c.cell, c.strategy,
                       c.distribution, a.count, a.mean, format_number(a.sd, 4), format_number(a.ci95_low, 4),
                       format_number(a.ci95_high, 4), describe_seeds(c.argos_seeds), f.count, f.mean,
                       format_number(f.sd, 4), format_number(f.ci95_low, 4), format_number(f.ci95_high, 4), c.ratio,
                       std::isnan(c.welch_p) ? std::string("n/a") : fmt::format("{:.6g}", c.welch_p),
                       c.within_tolerance ? "yes" : "no");
  }
  return csv;
}

std::string fidelity_markdown(const std::vector<FidelityCell>& cells, const FidelityProvenance& provenance) {
  std::string md = "# forage against ARGoS\n\n";
  for (const auto& line : provenance_lines(provenance)) md += "- " + line + "\n";
  md += "\nResources delivered per run: mean (SD, 95% CI of the mean, runs). Within +-10%: |forage / ARGoS - 1| <= 0.10.\n\n";
  md += "| cell | ARGoS | ARGoS seeds | forage | forage / ARGoS | Welch p | within +-10% |\n";
  md += "| --- | --- | --- | --- | --- | --- | --- |\n";
  int within = 0;
  for (const auto& c : cells) {
    within += c.within_tolerance ? 1 : 0;
    md += fmt::format("| {} | {} | {} | {} | {:.2f} | {} | {} |\n", c.cell, mean_sd_ci(c.argos_summary),
                      describe_seeds(c.argos_seeds), mean_sd_ci(c.forage_summary), c.ratio,
                      analysis::format_p_value(c.welch_p), c.within_tolerance ? "yes" : "no");
  }
  md += fmt::format("\n{} of {} cells within +-10%.\n", within, cells.size());
  md += "\nThe scenario forage ran:\n\n```yaml\n" + provenance.scenario_yaml + "```\n";
  return md;
}

void fidelity_plot(const std::vector<FidelityCell>& cells, const FidelityProvenance& provenance,
                   const std::string& path_png) {
  std::vector<analysis::BoxGroup> groups;
  for (const auto& c : cells) {
    groups.push_back({c.cell + " ARGoS", c.argos});
    groups.push_back({c.cell + " forage", c.forage});
  }
  const int width = std::clamp(static_cast<int>(groups.size()) * 110 + 200, 1000, 20000);
  analysis::box_plot(fmt::format("Resources delivered: ARGoS against forage {} ({})", provenance.forage_version,
                                 provenance.forage_commit.substr(0, 12)),
                     "resources delivered per run", groups, path_png, {}, {width, 800});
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
