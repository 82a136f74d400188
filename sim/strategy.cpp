#include "sim/strategy.hpp"

#include <algorithm>
#include <filesystem>
#include <numbers>

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "core/names.hpp"
#include "sim/scenario.hpp"

namespace forage::sim {

const std::vector<CpfaParameterInfo>& cpfa_parameter_info() {
  static const std::vector<CpfaParameterInfo> info = {
      {"probability_of_switching_to_search", "p_s", 0.0, 1.0},
      {"probability_of_returning_to_nest", "p_r", 0.0, 1.0},
      {"uninformed_search_variation", "omega", 0.0, 4 * std::numbers::pi},
      {"rate_of_informed_search_decay", "lambda_id", 0.0, 20.0},
      {"rate_of_site_fidelity", "lambda_sf", 0.0, 20.0},
      {"rate_of_laying_pheromone", "lambda_lp", 0.0, 20.0},
      {"rate_of_pheromone_decay", "lambda_pd", 0.0, 20.0},
  };
  return info;
}

namespace {
double CpfaParameters::*const kMembers[] = {
    &CpfaParameters::probability_of_switching_to_search, &CpfaParameters::probability_of_returning_to_nest,
    &CpfaParameters::uninformed_search_variation,        &CpfaParameters::rate_of_informed_search_decay,
    &CpfaParameters::rate_of_site_fidelity,              &CpfaParameters::rate_of_laying_pheromone,
    &CpfaParameters::rate_of_pheromone_decay,
};

CpfaParameters read_cpfa(YamlReader& reader) {
  CpfaParameters parameters;
  const auto& info = cpfa_parameter_info();
  for (std::size_t i = 0; i < info.size(); ++i)
    parameters.*kMembers[i] = reader.real_required(info[i].key, info[i].low, info[i].high);
  return parameters;
}

std::optional<Provenance> read_provenance(YamlReader& reader) {
  Provenance provenance;
  provenance.distribution = reader.text("provenance_distribution", "");
  provenance.scenario = reader.text("provenance_scenario", "");
  provenance.seed = reader.text("provenance_seed", "");
  provenance.generation = reader.text("provenance_generation", "");
  provenance.fitness = reader.text("provenance_fitness", "");
  provenance.source = reader.text("provenance_source", "");
  provenance.rescored_mean = reader.text("provenance_rescored_mean", "");
  provenance.rescored_ci95_low = reader.text("provenance_rescored_ci95_low", "");
  provenance.rescored_ci95_high = reader.text("provenance_rescored_ci95_high", "");
  provenance.rescored_trials = reader.text("provenance_rescored_trials", "");
  provenance.rescored_seed = reader.text("provenance_rescored_seed", "");
  if (provenance.distribution.empty() && provenance.source.empty() && provenance.seed.empty()) return std::nullopt;
  return provenance;
}

// An ADMA strategy file names its two CPFA files relative to itself, or by a
// shipped set name (CPFA_u) found beside it.
std::string resolve_beside(const std::string& adma_path, const std::string& name) {
  const std::filesystem::path given(name);
  if (given.is_absolute()) return name;
  const auto directory = std::filesystem::path(adma_path).parent_path();
  const auto beside = directory / given;
  // The non-throwing exists: a name too long for the file system is a name
  // that is not there, which the caller reports with its file and line.
  std::error_code error;
  if (std::filesystem::exists(beside, error)) return beside.string();
  const auto with_extension = directory / (name + ".yaml");
  if (std::filesystem::exists(with_extension, error)) return with_extension.string();
  return beside.string();
}

StrategyFile load_strategy_file(const std::string& path, std::vector<std::string>& chain);

// A file name that is not there and holds a control byte was most likely
// damaged (random bytes over a written file), not mistyped: say so, and where.
std::string damage_hint(const std::string& name) {
  const auto control = std::find_if(name.begin(), name.end(), [](char c) {
    const auto byte = static_cast<unsigned char>(c);
    return byte < 0x20 || byte == 0x7f;
  });
  if (control == name.end()) return "";
  return fmt::format("; byte {} of the name is the control byte {:#04x}: the file looks damaged",
                     control - name.begin() + 1, static_cast<unsigned char>(*control));
}

// The files being loaded, outermost first, as a person would follow them.
std::string describe_chain(const std::vector<std::string>& chain, const std::string& last) {
  std::string text;
  for (const auto& file : chain) text += file + " -> ";
  return text + last;
}

CpfaParameters load_cpfa_set(YamlReader& reader, const std::string& key, std::string& resolved,
                             std::vector<std::string>& chain) {
  const std::string name = reader.text(key, "");
  if (name.empty()) {
    if (reader.line_of(key) > 0) reader.fail(key, fmt::format("'{}' is empty; expected the path of a CPFA strategy file", key));
    reader.fail_missing(fmt::format("missing '{}' (the path of a CPFA strategy file)", key));
  }
  resolved = resolve_beside(reader.source(), name);
  std::error_code error;
  if (!std::filesystem::exists(resolved, error))
    reader.fail(key, fmt::format("'{}' = {}: no such file (looked for {} beside {}){}", key, name, resolved,
                                 reader.source(), damage_hint(name)));
  const std::string identity = std::filesystem::weakly_canonical(resolved, error).string();
  if (std::find(chain.begin(), chain.end(), identity) != chain.end())
    reader.fail(key, fmt::format("'{}' = {}: the strategy files refer to each other in a cycle: {}", key, name,
                                 describe_chain(chain, identity)));
  StrategyFile file;
  try {
    file = load_strategy_file(resolved, chain);
  } catch (const InputError& inner) {
    throw InputError(fmt::format("{}\n  (in the file named by '{}' at {}:{})", inner.what(), key, reader.source(),
                                 reader.line_of(key)));
  }
  if (!std::holds_alternative<CpfaParameters>(file.strategy))
    reader.fail(key, fmt::format("'{}' = {} must name a CPFA strategy file", key, name));
  return std::get<CpfaParameters>(file.strategy);
}

// A key that only one choice of `setting` reads, given with another: refused
// at its line rather than silently ignored.
void refuse_unless(YamlReader& reader, bool applies, const std::string& key, const std::string& needs) {
  if (!applies && reader.given(key)) reader.fail(key, fmt::format("'{}' is only read with {}", key, needs));
}

// The thresholds and the reading of ADMA's decision model (docs/model.md section 6, "Readings").
void read_adma_reading(YamlReader& reader, AdmaSettings& settings) {
  const std::string response = reader.choice("response", {"hill", "gate"}, "hill");
  const bool gate = response == "gate";
  settings.response = gate ? AdmaResponse::gate : AdmaResponse::hill;
  // A gate's threshold is the probability a draw falls below.
  const double high = gate ? 1.0 : 1.0e6;
  for (const char* key : {"pickup_threshold", "nest_threshold"})
    if (gate && reader.given(key) && reader.real(key, 0.0, 1.0e6, 0.0) > 1.0)
      reader.fail(key, fmt::format("'{}' with response: gate is the probability of the 'yes' path; expected a "
                                   "number in [0, 1]",
                                   key));
  settings.pickup_threshold = reader.real("pickup_threshold", 0.0, high, settings.pickup_threshold);
  settings.nest_threshold = reader.real("nest_threshold", 0.0, high, settings.nest_threshold);
  refuse_unless(reader, !gate, "response_exponent", "response: hill");
  settings.response_exponent = reader.real("response_exponent", 0.1, 20.0, settings.response_exponent);
  for (const char* key : {"pickup_count", "nest_count"}) refuse_unless(reader, gate, key, "response: gate");
  settings.pickup_count = reader.real("pickup_count", 0.0, 1.0e6, settings.pickup_count);
  settings.nest_count = reader.real("nest_count", 0.0, 1.0e6, settings.nest_count);

  const bool radius = reader.choice("pickup_region", {"survey", "radius"}, "survey") == "radius";
  refuse_unless(reader, radius, "pickup_radius", "pickup_region: radius");
  if (radius && !reader.given("pickup_radius"))
    reader.fail("pickup_region", "'pickup_region: radius' needs 'pickup_radius' (metres around the pickup)");
  settings.pickup_radius = reader.real("pickup_radius", 0.01, 10.0, settings.pickup_radius);

  const bool recent = reader.choice("nest_stimulus", {"active", "recent"}, "active") == "recent";
  refuse_unless(reader, recent, "nest_window", "nest_stimulus: recent");
  if (recent && !reader.given("nest_window"))
    reader.fail("nest_stimulus", "'nest_stimulus: recent' needs 'nest_window' (seconds since a trail was laid)");
  settings.nest_window = reader.real("nest_window", 1.0, 1.0e6, settings.nest_window);
  settings.nest_returns_to_uniform = reader.flag("nest_returns_to_uniform", settings.nest_returns_to_uniform);
}

StrategyFile load_strategy_file(const std::string& path, std::vector<std::string>& chain) {
  std::error_code error;
  chain.push_back(std::filesystem::weakly_canonical(path, error).string());
  YamlReader reader = YamlReader::load_file(path);
  StrategyFile file;
  file.name = reader.text("name", std::filesystem::path(path).stem().string());
  if (const std::string problem = name_problem(file.name); !problem.empty()) reader.fail("name", problem);
  file.evolved_for = reader.text("evolved_for", "");
  if (!file.evolved_for.empty()) parse_distribution(file.evolved_for, path + ": evolved_for");
  const std::string algorithm = reader.choice("algorithm", {"cpfa", "adma", "ddsa"}, "cpfa");
  if (algorithm == "cpfa") {
    file.strategy = read_cpfa(reader);
    file.provenance = read_provenance(reader);
  } else if (algorithm == "adma") {
    AdmaSettings settings;
    settings.uniform_strategy = load_cpfa_set(reader, "uniform_strategy", settings.uniform_strategy_file, chain);
    settings.clustered_strategy =
        load_cpfa_set(reader, "clustered_strategy", settings.clustered_strategy_file, chain);
    read_adma_reading(reader, settings);
    file.strategy = settings;
  } else {
    DdsaSettings settings;
    settings.searcher_gap = reader.real("searcher_gap", 0.001, 100.0, settings.searcher_gap);
    settings.circuits = static_cast<int>(reader.whole("circuits", 1, 100000, settings.circuits));
    settings.ticks_per_second =
        static_cast<int>(reader.whole("ticks_per_second", 1, 1000, settings.ticks_per_second));
    settings.arrival_tolerance = reader.real("arrival_tolerance", 0.0001, 10.0, settings.arrival_tolerance);
    settings.heading_tolerance = reader.real("heading_tolerance", 0.0001, kMaxHeadingTolerance, settings.heading_tolerance);
    file.strategy = settings;
  }
  reader.reject_unknown_keys();
  chain.pop_back();
  return file;
}

}  // namespace

std::vector<double> to_vector(const CpfaParameters& parameters) {
  std::vector<double> values;
  for (const auto member : kMembers) values.push_back(parameters.*member);
  return values;
}

CpfaParameters cpfa_from_vector(const std::vector<double>& values) {
  CpfaParameters parameters;
  for (std::size_t i = 0; i < std::size(kMembers) && i < values.size(); ++i) parameters.*kMembers[i] = values[i];
  return parameters;
}

StrategyFile load_strategy(const std::string& path) {
  std::vector<std::string> chain;
  return load_strategy_file(path, chain);
}

std::string cpfa_strategy_to_yaml(const std::string& name, const std::string& evolved_for,
                                  const CpfaParameters& parameters, const std::optional<Provenance>& provenance) {
  std::string text = fmt::format("# CPFA strategy: the 7 parameters of docs/model.md, \"CPFA\" (omega in radians).\n");
  text += fmt::format("name: {}\nalgorithm: cpfa\n", name);
  if (!evolved_for.empty()) text += fmt::format("evolved_for: {}\n", evolved_for);
  const auto& info = cpfa_parameter_info();
  for (std::size_t i = 0; i < info.size(); ++i)
    text += fmt::format("{}: {}  # {}\n", info[i].key, parameters.*kMembers[i], info[i].symbol);
  if (provenance) {
    text += fmt::format("provenance_distribution: {}\n", provenance->distribution);
    text += fmt::format("provenance_scenario: \"{}\"\n", provenance->scenario);
    text += fmt::format("provenance_seed: \"{}\"\n", provenance->seed);
    text += fmt::format("provenance_generation: \"{}\"\n", provenance->generation);
    text += fmt::format("provenance_fitness: \"{}\"\n", provenance->fitness);
    text += fmt::format("provenance_source: \"{}\"\n", provenance->source);
    if (!provenance->rescored_mean.empty()) {
      text += fmt::format("provenance_rescored_mean: \"{}\"  # resources delivered on fresh seeds\n",
                          provenance->rescored_mean);
      text += fmt::format("provenance_rescored_ci95_low: \"{}\"\n", provenance->rescored_ci95_low);
      text += fmt::format("provenance_rescored_ci95_high: \"{}\"\n", provenance->rescored_ci95_high);
      text += fmt::format("provenance_rescored_trials: \"{}\"\n", provenance->rescored_trials);
      text += fmt::format("provenance_rescored_seed: \"{}\"  # trial t: derive_seed(this, t)\n",
                          provenance->rescored_seed);
    }
  }
  return text;
}

std::string adma_reading_yaml(const AdmaSettings& settings) {
  const AdmaSettings today;
  std::string text;
  if (settings.response == AdmaResponse::gate) {
    text += "response: gate  # P = theta when the stimulus is above the count, else 0\n";
    text += fmt::format("pickup_count: {}\nnest_count: {}\n", settings.pickup_count, settings.nest_count);
  } else if (settings.response_exponent != today.response_exponent) {
    text += fmt::format("response_exponent: {}  # n in s^n / (s^n + theta^n)\n", settings.response_exponent);
  }
  if (settings.pickup_radius > 0.0)
    text += fmt::format("pickup_region: radius\npickup_radius: {}  # m\n", settings.pickup_radius);
  if (settings.nest_window > 0.0)
    text += fmt::format("nest_stimulus: recent\nnest_window: {}  # s\n", settings.nest_window);
  if (settings.nest_returns_to_uniform) text += "nest_returns_to_uniform: true\n";
  return text;
}

std::string adma_strategy_to_yaml(const std::string& name, const std::string& uniform_strategy_file,
                                  const std::string& clustered_strategy_file, const AdmaSettings& settings) {
  return fmt::format(
             "# ADMA: every robot starts on the uniform strategy and re-decides by response thresholds.\n"
             "name: {}\nalgorithm: adma\nuniform_strategy: \"{}\"  # relative to this file\n"
             "clustered_strategy: \"{}\"\npickup_threshold: {}  # theta_1\nnest_threshold: {}  # theta_2\n",
             name, uniform_strategy_file, clustered_strategy_file, settings.pickup_threshold,
             settings.nest_threshold) +
         adma_reading_yaml(settings);
}

const char* algorithm_name(const Strategy& strategy) {
  if (std::holds_alternative<CpfaParameters>(strategy)) return "cpfa";
  if (std::holds_alternative<AdmaSettings>(strategy)) return "adma";
  return "ddsa";
}

}  // namespace forage::sim
