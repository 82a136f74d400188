#include "tools/common_options.hpp"

#include <charconv>

#include "core/input_error.hpp"
#include "evaluators/backend.hpp"
#include "sim/placement.hpp"

namespace forage::tools {

void add_scenario_options(CLI::App& command, ScenarioOptions& options) {
  command.add_option("--scenario", options.scenario_file, "Scenario YAML file (default: the built-in default scenario, as params/scenario.yaml)");
  command.add_option("--set", options.settings, "Override a setting, e.g. --set robots=48 --set duration=600 (repeatable; each key once)")
      ->type_name("KEY=VALUE");
}

const CLI::Validator& seed_validator() {
  // CLI11 would wrap -1 and clamp 2^64 to 2^64-1; a seed is checked as text.
  static const CLI::Validator validator(
      [](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [last, error] = std::from_chars(text.data(), end, value);
        if (text.empty() || error != std::errc() || last != end)
          return "a seed must be a whole number in [0, 18446744073709551615], got '" + text + "'";
        return {};
      },
      "SEED");
  return validator;
}

void add_seed_option(CLI::App& command, std::uint64_t& seed) {
  command.add_option("--seed", seed, "Base random seed (same seed, same result)")
      ->capture_default_str()
      ->check(seed_validator());
}

void add_threads_option(CLI::App& command, int& threads) {
  command.add_option("--threads", threads, "Worker threads (0: all cores); results do not depend on it")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
}

void add_distribution_option(CLI::App& command, std::string& distribution, bool required) {
  auto* option = command.add_option("--distribution,-d", distribution,
                                    "Resource distribution: uniform, clustered, powerlaw, jumble or mystery");
  if (required) option->required();
}

sim::Scenario load_scenario_options(const ScenarioOptions& options, Overrides& overrides) {
  return options.scenario_file.empty() ? sim::default_scenario(&overrides)
                                       : sim::load_scenario(options.scenario_file, &overrides);
}

StrategyRunInputs load_strategy_run_inputs(const std::string& strategy, const std::string& distribution,
                                           const ScenarioOptions& scenario_options) {
  auto file = find_strategy_option(strategy);
  const auto parsed = sim::parse_distribution(distribution);
  Overrides overrides(scenario_options.settings);
  auto scenario = load_scenario_options(scenario_options, overrides);
  overrides.reject_unused(sim::scenario_keys());
  return {std::move(file), parsed, scenario, overrides.entries()};
}

void check_before_trials(const sim::Scenario& scenario, const std::vector<sim::Distribution>& distributions,
                         int threads, std::int64_t stored_results) {
  for (const auto distribution : distributions) sim::check_placement_feasible(scenario, distribution);
  evaluators::check_memory_budget(scenario, threads, stored_results);
}

}  // namespace forage::tools
