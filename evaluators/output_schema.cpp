#include "evaluators/output_schema.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "core/build_info.hpp"
#include "core/text.hpp"

namespace forage::evaluators {

namespace {

// scenario_to_yaml's "key: value" lines as (key, value) pairs, the values as
// it wrote them (a quoted resources_file path unquoted).
std::vector<std::pair<std::string, std::string>> scenario_entries(const sim::Scenario& scenario) {
  std::vector<std::pair<std::string, std::string>> entries;
  for (const auto& entry : YAML::Load(sim::scenario_to_yaml(scenario)))
    entries.emplace_back(entry.first.Scalar(), entry.second.Scalar());
  return entries;
}

// A CSV cell: quoted when it holds a comma, a quote or a line break.
std::string cell(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace

StrategyRecord record_of(const sim::FoundStrategy& found) {
  return {found.file.name, sim::algorithm_name(found.file.strategy), found.files, found.hashes};
}

namespace {

// `content` as one comment line: a control character (a newline in a path or
// a command) is written as an escape, so no value can start a line of its own.
std::string comment_line(const std::string& content) { return "# " + visible_controls(content) + "\n"; }

}  // namespace

std::string provenance_comment(const OutputProvenance& provenance) {
  std::string text = comment_line(fmt::format("forage {} commit {}", forage_version(), forage_commit()));
  if (!provenance.command.empty()) text += comment_line("command: " + provenance.command);
  std::string overrides;
  for (const auto& [key, value] : provenance.overrides) overrides += fmt::format("; --set {}={}", key, value);
  std::string scenario = fmt::format("scenario ({}{}):", provenance.scenario_source, overrides);
  for (const auto& [key, value] : scenario_entries(provenance.scenario)) scenario += fmt::format(" {}={}", key, value);
  text += comment_line(scenario);
  if (!provenance.seeds.empty()) text += comment_line("seeds: " + provenance.seeds);
  for (const auto& strategy : provenance.strategies) {
    std::string line = fmt::format("strategy {} ({}):", strategy.name, strategy.algorithm);
    for (std::size_t i = 0; i < strategy.files.size(); ++i)
      line += fmt::format(" {} {}", strategy.files[i], i < strategy.hashes.size() ? strategy.hashes[i] : "");
    text += comment_line(line);
  }
  return text;
}

std::string strategy_file_head(const std::string& command) {
  std::string text = comment_line(fmt::format("forage {} commit {}", forage_version(), forage_commit()));
  if (!command.empty()) text += comment_line("command: " + command);
  return text;
}

nlohmann::json provenance_json(const OutputProvenance& provenance) {
  nlohmann::json json;
  json["forage_version"] = forage_version();
  json["forage_commit"] = forage_commit();
  json["command"] = provenance.command;
  json["scenario_source"] = provenance.scenario_source;
  json["overrides"] = nlohmann::json::object();
  for (const auto& [key, value] : provenance.overrides) json["overrides"][key] = value;
  json["scenario"] = nlohmann::json::object();
  for (const auto& [key, value] : scenario_entries(provenance.scenario)) {
    // Numbers stay numbers (every scenario value is one).
    try {
      std::size_t used = 0;
      const double number = std::stod(value, &used);
      if (used == value.size() && value.find_first_not_of("-0123456789") == std::string::npos)
        json["scenario"][key] = std::stoll(value);
      else if (used == value.size())
        json["scenario"][key] = number;
      else
        json["scenario"][key] = value;
    } catch (const std::exception&) {
      json["scenario"][key] = value;
    }
  }
  json["seeds"] = provenance.seeds;
  json["strategies"] = nlohmann::json::array();
  for (const auto& strategy : provenance.strategies) {
    nlohmann::json files = nlohmann::json::array();
    for (std::size_t i = 0; i < strategy.files.size(); ++i)
      files.push_back({{"path", strategy.files[i]}, {"hash", i < strategy.hashes.size() ? strategy.hashes[i] : ""}});
    json["strategies"].push_back({{"name", strategy.name}, {"algorithm", strategy.algorithm}, {"files", files}});
  }
  return json;
}

const std::vector<std::string>& run_columns() {
  static const std::vector<std::string> columns = {
      "distribution",          "strategy",
      "trial",                 "seed",
      "delivered",             "deliveries_per_minute",
      "collisions",            "pheromones_laid",
      "site_fidelity_returns", "distance_driven",
      "uniform_strategy_choices", "clustered_strategy_choices",
      "initially_isolated_resources", "initial_resources",
      "placed_distribution"};
  return columns;
}

std::string run_csv_header() {
  std::string header;
  for (const auto& column : run_columns()) header += (header.empty() ? "" : ",") + column;
  return header + "\n";
}

std::string run_csv_row(const std::string& distribution, const std::string& strategy, int trial, std::uint64_t seed,
                        const sim::RunResult& r) {
  return fmt::format("{},{},{},{},{},{:.4f},{},{},{},{:.3f},{},{},{},{},{}\n", cell(distribution), cell(strategy),
                     trial, seed, r.resources_delivered, r.deliveries_per_minute, r.collisions, r.pheromones_laid,
                     r.site_fidelity_returns, r.distance_driven, r.uniform_strategy_choices,
                     r.clustered_strategy_choices, r.initially_isolated_resources, r.initial_resources,
                     r.placed_distribution);
}

nlohmann::json run_json(const std::string& distribution, const std::string& strategy, int trial, std::uint64_t seed,
                        const sim::RunResult& r) {
  return {{"distribution", distribution},
          {"strategy", strategy},
          {"trial", trial},
          {"seed", seed},
          {"delivered", r.resources_delivered},
          {"deliveries_per_minute", r.deliveries_per_minute},
          {"collisions", r.collisions},
          {"pheromones_laid", r.pheromones_laid},
          {"site_fidelity_returns", r.site_fidelity_returns},
          {"distance_driven", r.distance_driven},
          {"uniform_strategy_choices", r.uniform_strategy_choices},
          {"clustered_strategy_choices", r.clustered_strategy_choices},
          {"initially_isolated_resources", r.initially_isolated_resources},
          {"initial_resources", r.initial_resources},
          {"placed_distribution", r.placed_distribution},
          {"delivered_by_minute", r.delivered_by_minute}};
}

std::string minute_csv_header() { return "distribution,strategy,trial,minute,delivered\n"; }

std::string minute_csv_rows(const std::string& distribution, const std::string& strategy, int trial,
                            const sim::RunResult& result) {
  std::string rows;
  for (std::size_t m = 0; m < result.delivered_by_minute.size(); ++m)
    rows += fmt::format("{},{},{},{},{}\n", cell(distribution), cell(strategy), trial, m + 1,
                        result.delivered_by_minute[m]);
  return rows;
}

}  // namespace forage::evaluators
