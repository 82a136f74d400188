#include "comparison/finished_trials.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/csv.hpp"
#include "core/input_error.hpp"
#include "sim/placement.hpp"

namespace forage::evaluators {

namespace {

template <typename Number>
bool parse_number(const std::string& text, Number& value) {
  const auto [last, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && last == text.data() + text.size();
}

// What is wrong with a finished trial's numbers (empty when nothing): forage
// writes them, so anything out of range means the file was damaged.
std::string implausible_result(const sim::RunResult& r) {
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

}  // namespace

std::string finished_trial_line(std::size_t index, std::uint64_t seed, const sim::RunResult& r) {
  return fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", index, seed, r.resources_delivered,
                     r.deliveries_per_minute, r.collisions, r.pheromones_laid, r.site_fidelity_returns,
                     r.distance_driven, r.uniform_strategy_choices, r.clustered_strategy_choices,
                     r.initially_isolated_resources, r.initial_resources, r.placed_distribution, r.delivery_hash,
                     fmt::join(r.delivered_by_minute, " "));
}

std::string finished_trials_text(const std::string& lines) {
  // Only forage writes this file: the hash of the lines above it makes an
  // edit (or a damaged block) refused on --resume instead of reported.
  return with_rows_hash(std::string(kFinishedTrialsHeader) + "\n" + lines);
}

std::vector<FinishedTrialRow> parse_finished_trial_rows(const std::string& whole_text, const std::string& source) {
  std::string text;
  const RowsHash hash = check_rows_hash(whole_text, &text);
  if (hash != RowsHash::matches)
    throw_input_error(source, static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1,
                      hash == RowsHash::missing
                          ? "no '# rows xxh64:...' line at its end: the file is cut short, edited or older than this "
                            "forage; nothing was changed (start the comparison over with forage compare --force)"
                          : "the rows do not match their hash: the file was edited or damaged; nothing was changed "
                            "(start the comparison over with forage compare --force)");
  std::vector<FinishedTrialRow> rows;
  std::istringstream lines(text);
  std::string line;
  int number = 1;
  if (!std::getline(lines, line) || line != kFinishedTrialsHeader)
    throw_input_error(source, 1, "not a forage finished-trials file (unexpected header)");
  while (std::getline(lines, line)) {
    ++number;
    const std::vector<std::string> fields = csv_fields(line);  // the last is empty for a run without minutes
    const auto bad = [&](const std::string& what) { throw_input_error(source, number, what); };
    if (fields.size() != 15) bad("expected 15 fields");
    FinishedTrialRow row;
    row.line = number;
    sim::RunResult& r = row.result;
    if (!parse_number(fields[0], row.index)) bad("the trial index is not a whole number");
    if (!parse_number(fields[1], row.seed)) bad("the seed is not a whole number");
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
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace forage::evaluators
