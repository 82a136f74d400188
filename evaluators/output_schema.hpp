#pragma once
// The one output schema of forage (documented in docs/outputs.md): the
// per-run columns shared by `evaluate --csv`, compare's runs.csv and the
// deliveries-over-time files, and the provenance every output file carries
// (forage version and commit, command, full scenario with its overrides,
// seeds, strategies with the content hash of every file they were read from).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "sim/scenario.hpp"
#include "sim/strategy_library.hpp"
#include "sim/trial.hpp"

namespace forage::evaluators {

// A strategy as recorded: its label, file and the hash of each file read.
struct StrategyRecord {
  std::string name;
  std::string algorithm;  // cpfa, adma or ddsa
  std::vector<std::string> files;
  std::vector<std::string> hashes;
};
StrategyRecord record_of(const sim::FoundStrategy& found);

struct OutputProvenance {
  std::string command;          // the command line (core/build_info.hpp)
  std::string scenario_source;  // "built-in default" or the --scenario file
  std::vector<std::pair<std::string, std::string>> overrides;  // --set key=value, in order
  sim::Scenario scenario;       // the full scenario, overrides applied
  std::string seeds;            // how every seed was made, in words
  std::vector<StrategyRecord> strategies;
};

// Lines starting with "# " for the head of a CSV (or YAML) file:
//   # forage 0.1.0 commit 0123abcd...
//   # command: forage evaluate ...
//   # scenario (built-in default; --set robots=48): arena_size=10 robots=48 ...
//   # seeds: ...
//   # strategy CPFA_u: params/CPFA_u.yaml xxh64:...
// Readers skip lines starting with '#' (pandas comment='#', R comment.char='#').
std::string provenance_comment(const OutputProvenance& provenance);
// The head of a strategy file forage writes: "# forage 0.1.0 commit ..." and,
// when given, "# command: ...", so a file copied out of its run directory
// still says what made it (the provenance_* keys say how it was chosen).
std::string strategy_file_head(const std::string& command = "");
// The same as a JSON object (summary.json's and --json's "provenance").
nlohmann::json provenance_json(const OutputProvenance& provenance);

// The per-run columns, in order (docs/outputs.md says what each means):
// distribution, strategy, trial, seed, delivered, deliveries_per_minute,
// collisions, pheromones_laid, site_fidelity_returns, distance_driven,
// uniform_strategy_choices, clustered_strategy_choices,
// initially_isolated_resources, initial_resources, placed_distribution.
const std::vector<std::string>& run_columns();
std::string run_csv_header();
std::string run_csv_row(const std::string& distribution, const std::string& strategy, int trial, std::uint64_t seed,
                        const sim::RunResult& result);
// The same fields as a JSON object.
nlohmann::json run_json(const std::string& distribution, const std::string& strategy, int trial, std::uint64_t seed,
                        const sim::RunResult& result);

// Deliveries over time, long format: distribution, strategy, trial, minute
// (1-based: the end of that simulated minute), delivered (cumulative).
std::string minute_csv_header();
std::string minute_csv_rows(const std::string& distribution, const std::string& strategy, int trial,
                            const sim::RunResult& result);

}  // namespace forage::evaluators
