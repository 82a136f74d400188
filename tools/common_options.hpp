#pragma once
// Options shared by several subcommands, defined once.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/atomic_file.hpp"
#include "core/yaml_reader.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"
#include "sim/strategy_library.hpp"

namespace forage::tools {

struct ScenarioOptions {
  std::string scenario_file;          // --scenario, empty: the default scenario
  std::vector<std::string> settings;  // --set key=value
};

void add_scenario_options(CLI::App& command, ScenarioOptions& options);
void add_seed_option(CLI::App& command, std::uint64_t& seed);
// Refuses a --seed that is not a whole number in [0, 2^64-1] (no wrapping, no clamping).
const CLI::Validator& seed_validator();
void add_threads_option(CLI::App& command, int& threads);
void add_distribution_option(CLI::App& command, std::string& distribution, bool required = true);

// The scenario from --scenario (or the default) with the --set overrides it
// knows; overrides it does not know are left in `overrides` for other readers.
sim::Scenario load_scenario_options(const ScenarioOptions& options, Overrides& overrides);

// What a command that runs one strategy reads first: the strategy file, the
// distribution and the scenario with its --set overrides (any --set it does
// not know is refused). Every error is an InputError; nothing has run yet.
struct StrategyRunInputs {
  sim::FoundStrategy strategy;
  sim::Distribution distribution;
  sim::Scenario scenario;
  std::vector<std::pair<std::string, std::string>> overrides;  // the --set key=value applied, in order (for provenance)
};
StrategyRunInputs load_strategy_run_inputs(const std::string& strategy, const std::string& distribution,
                                           const ScenarioOptions& scenario_options);

// Feasibility and memory, before any trial allocates: resources that the
// spacing rules cannot place on any of `distributions` (sim/placement.hpp),
// and trials (one per thread) that would need more memory than the limit
// (evaluators/backend.hpp), with `stored_results` results kept in memory.
// InputErrors with the figures.
void check_before_trials(const sim::Scenario& scenario, const std::vector<sim::Distribution>& distributions, int threads,
                         std::int64_t stored_results = 0);

// Strategy lookup and output paths live below the command line and the Python
// module (sim/strategy_library.hpp, core/atomic_file.hpp), so both find alike.
using sim::find_strategies_option;
using sim::find_strategy_option;
using sim::params_directory;
using forage::check_output_directory;
using forage::check_output_path;

}  // namespace forage::tools
