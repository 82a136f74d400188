#pragma once
// The rows of DIR/finished_trials.csv (see comparison/comparison_state.hpp):
// one finished trial a line, by its index in the plan's trial order, with a
// rows hash at the end (only forage writes the file). Kept apart from the
// plan, on core and sim only, so the fuzz build (tools/fuzz.sh) reaches the
// reader too.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/trial.hpp"

namespace forage::evaluators {

inline constexpr const char* kFinishedTrialsHeader =
    "index,seed,resources_delivered,deliveries_per_minute,collisions,pheromones_laid,site_fidelity_returns,"
    "distance_driven,uniform_strategy_choices,clustered_strategy_choices,initially_isolated_resources,"
    "initial_resources,placed_distribution,delivery_hash,delivered_by_minute";

struct FinishedTrialRow {
  int line = 0;            // in the file, for messages
  std::size_t index = 0;   // the trial's index in the plan
  std::uint64_t seed = 0;  // its seed, as the plan draws it
  sim::RunResult result;
};

// One line (with its line break): "{}" of a double is the shortest text that
// reads back to the same bits; the by-minute deliveries are space-separated.
std::string finished_trial_line(std::size_t index, std::uint64_t seed, const sim::RunResult& result);

// The header line, `lines` (finished_trial_line's), and the rows hash.
std::string finished_trials_text(const std::string& lines);

// Every row, each checked on its own: the rows hash, the header, 15 fields of
// numbers, and results a run can give (counts >= 0, delivered <= the
// resources, finite rates and distances, by-minute deliveries cumulative and
// ending at the delivered count). InputError with `source` and the line
// otherwise. Whether a row belongs to a plan is the caller's check.
std::vector<FinishedTrialRow> parse_finished_trial_rows(const std::string& text, const std::string& source);

}  // namespace forage::evaluators
