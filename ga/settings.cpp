#include "ga/settings.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/input_error.hpp"

namespace forage::ga {

const std::vector<std::string>& ga_setting_keys() {
  static const std::vector<std::string> keys{
      "population", "generations", "trials", "adaptive_trials", "tournament", "crossover",      "crossover_rate",
      "mutation_rate", "mutation_sigma", "elites", "blx_alpha",  "sbx_eta",        "target_fitness",
      "stall_generations", "wall_time_limit", "seed", "encoding", "mutation", "elite_scores", "immigrants"};
  return keys;
}

namespace {

template <typename Enum, std::size_t N>
Enum read_choice(YamlReader& reader, const std::string& key, const std::array<std::string_view, N>& spellings,
                 Enum fallback) {
  const std::vector<std::string> names(spellings.begin(), spellings.end());
  const std::string value =
      reader.choice(key, names, std::string(spellings[static_cast<std::size_t>(fallback)]));
  for (std::size_t i = 0; i < N; ++i)
    if (spellings[i] == value) return static_cast<Enum>(i);
  return fallback;
}

template <typename Enum, std::size_t N>
std::string spelling(const std::array<std::string_view, N>& spellings, Enum value) {
  return std::string(spellings[static_cast<std::size_t>(value)]);
}

}  // namespace

GaSettings::GaSettings()
    : population(100),
      generations(100),
      trials(8),
      adaptive_trials(0),
      tournament(2),
      crossover(Crossover::uniform),
      crossover_rate(1.0),
      mutation_rate(0.3),
      mutation_sigma(0.1),
      elites(4),
      blx_alpha(0.5),
      sbx_eta(15.0),
      target_fitness(std::nullopt),
      stall_generations(0),
      wall_time_limit(0.0),
      seed(1),
      encoding(Encoding::scaled),
      mutation(Mutation::self_adaptive),
      elite_scores(EliteScores::accumulate),
      immigrants(0.1) {}

GaSettings GaSettings::classic(GaSettings settings) {
  settings.encoding = Encoding::natural;
  settings.mutation = Mutation::fixed;
  settings.mutation_rate = 0.1;
  settings.mutation_sigma = 0.05;
  settings.elites = 1;
  settings.elite_scores = EliteScores::replace;
  settings.immigrants = 0.0;
  return settings;
}

int immigrant_count(const GaSettings& settings) {
  return static_cast<int>(settings.immigrants * settings.population);
}

// A setting bounded by the population (elites, tournament): the error says
// where each of the two values came from, so a --set population=N that
// shrinks the bound is not blamed on the file that holds the other key.
static void check_below_population(const YamlReader& reader, const std::string& key, int low, int value, int limit,
                                   int population) {
  if (value < limit) return;
  throw InputError(fmt::format("{}: '{}' must be a whole number in [{}, {}], got {}, because population = {} ({}); "
                               "lower it too (--set {}={})",
                               reader.where(key), key, low, limit - 1, value, population, reader.where("population"), key,
                               limit - 1));
}

GaSettings read_ga_settings(YamlReader& reader) {
  constexpr double infinity = std::numeric_limits<double>::infinity();
  const GaSettings defaults;
  GaSettings settings;
  settings.population = static_cast<int>(reader.whole("population", 2, 1000000, defaults.population));
  settings.generations = static_cast<int>(reader.whole("generations", 1, 100000000, defaults.generations));
  settings.trials = static_cast<int>(reader.whole("trials", 1, 1000000, defaults.trials));
  settings.adaptive_trials =
      static_cast<int>(reader.whole("adaptive_trials", 0, settings.trials - 1, defaults.adaptive_trials));
  settings.tournament = static_cast<int>(reader.whole("tournament", 1, 1000000, defaults.tournament));
  check_below_population(reader, "tournament", 1, settings.tournament, settings.population + 1, settings.population);
  std::vector<std::string> names(crossover_names.begin(), crossover_names.end());
  settings.crossover =
      *crossover_from_string(reader.choice("crossover", names, std::string(to_string(defaults.crossover))));
  settings.crossover_rate = reader.real("crossover_rate", 0.0, 1.0, defaults.crossover_rate);
  settings.mutation_rate = reader.real("mutation_rate", 0.0, 1.0, defaults.mutation_rate);
  settings.mutation_sigma = reader.real("mutation_sigma", 0.0, 10.0, defaults.mutation_sigma);
  settings.elites = static_cast<int>(reader.whole("elites", 0, 1000000, defaults.elites));
  check_below_population(reader, "elites", 0, settings.elites, settings.population, settings.population);
  settings.blx_alpha = reader.real("blx_alpha", 0.0, 10.0, defaults.blx_alpha);
  settings.sbx_eta = reader.real("sbx_eta", 0.0, 1000.0, defaults.sbx_eta);
  // A number or "none"; read as text first, then as a checked number.
  if (reader.text("target_fitness", "none") != "none")
    settings.target_fitness = reader.real("target_fitness", -infinity, infinity, 0.0);
  settings.stall_generations =
      static_cast<int>(reader.whole("stall_generations", 0, 100000000, defaults.stall_generations));
  settings.wall_time_limit = reader.real("wall_time_limit", 0.0, infinity, defaults.wall_time_limit);
  settings.seed = reader.seed("seed", defaults.seed);
  settings.encoding = read_choice(reader, "encoding", encoding_names, defaults.encoding);
  settings.mutation = read_choice(reader, "mutation", mutation_names, defaults.mutation);
  settings.elite_scores = read_choice(reader, "elite_scores", elite_scores_names, defaults.elite_scores);
  settings.immigrants = reader.real("immigrants", 0.0, 0.99, defaults.immigrants);
  if (settings.elites + immigrant_count(settings) >= settings.population)
    throw InputError(fmt::format("{}: elites ({}) and immigrants ({} of {}) leave no room for children",
                                 reader.source(), settings.elites, settings.immigrants, settings.population));
  reader.reject_unknown_keys();
  return settings;
}

GaSettings load_ga_settings_file(const std::string& path, Overrides* overrides) {
  YamlReader reader = YamlReader::load_file(path, overrides);
  return read_ga_settings(reader);
}

GaSettings load_ga_settings_text(const std::string& text, const std::string& source, Overrides* overrides) {
  YamlReader reader = YamlReader::load_text(text, source, overrides);
  return read_ga_settings(reader);
}

GaSettings load_default_ga_settings(Overrides* overrides) {
  return load_ga_settings_text(default_ga_settings_text(), "built-in GA defaults (params/ga.yaml)", overrides);
}

std::vector<std::pair<std::string, std::string>> settings_entries(const GaSettings& settings) {
  // fmt's "{}" for a double is the shortest text that parses back to the same bits.
  return {
      {"population", fmt::format("{}", settings.population)},
      {"generations", fmt::format("{}", settings.generations)},
      {"trials", fmt::format("{}", settings.trials)},
      {"adaptive_trials", fmt::format("{}", settings.adaptive_trials)},
      {"tournament", fmt::format("{}", settings.tournament)},
      {"crossover", std::string(to_string(settings.crossover))},
      {"crossover_rate", fmt::format("{}", settings.crossover_rate)},
      {"mutation_rate", fmt::format("{}", settings.mutation_rate)},
      {"mutation_sigma", fmt::format("{}", settings.mutation_sigma)},
      {"elites", fmt::format("{}", settings.elites)},
      {"blx_alpha", fmt::format("{}", settings.blx_alpha)},
      {"sbx_eta", fmt::format("{}", settings.sbx_eta)},
      {"target_fitness", settings.target_fitness ? fmt::format("{}", *settings.target_fitness) : "none"},
      {"stall_generations", fmt::format("{}", settings.stall_generations)},
      {"wall_time_limit", fmt::format("{}", settings.wall_time_limit)},
      {"seed", fmt::format("{}", settings.seed)},
      {"encoding", spelling(encoding_names, settings.encoding)},
      {"mutation", spelling(mutation_names, settings.mutation)},
      {"elite_scores", spelling(elite_scores_names, settings.elite_scores)},
      {"immigrants", fmt::format("{}", settings.immigrants)},
  };
}

std::string canonical_settings_text(const GaSettings& settings) {
  std::string text;
  for (const auto& [key, value] : settings_entries(settings)) text += fmt::format("{}: {}\n", key, value);
  return text;
}

}  // namespace forage::ga
