// GA settings: the shipped file equals the built-in defaults, --set works, and
// bad input names the file, line and what was expected.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "core/input_error.hpp"
#include "ga/settings.hpp"

namespace forage::ga {
namespace {

const std::string ga_yaml = std::string(FORAGE_SOURCE_DIR) + "/params/ga.yaml";

std::string write_temporary(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("forage_ga_settings_" + name + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

// The message of the InputError `load` throws ("" and a failure when none).
template <typename Load>
std::string input_error_of(Load load) {
  try {
    load();
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

TEST(GaSettings, ShippedFileEqualsTheBuiltInDefaults) {
  const GaSettings defaults;  // the constructor's defaults: docs/model.md section 7
  EXPECT_EQ(defaults.population, 100);
  EXPECT_EQ(defaults.generations, 100);
  EXPECT_EQ(defaults.trials, 8);
  EXPECT_EQ(defaults.tournament, 2);
  EXPECT_EQ(defaults.crossover, Crossover::uniform);
  EXPECT_EQ(defaults.mutation_rate, 0.3);
  EXPECT_EQ(defaults.mutation_sigma, 0.1);
  EXPECT_EQ(defaults.elites, 4);
  EXPECT_EQ(defaults.encoding, Encoding::scaled);
  EXPECT_EQ(defaults.mutation, Mutation::self_adaptive);
  EXPECT_EQ(defaults.elite_scores, EliteScores::accumulate);
  EXPECT_EQ(defaults.immigrants, 0.1);
  // The classic GA of docs/model.md section 7, as first shipped.
  const GaSettings classic = GaSettings::classic(defaults);
  EXPECT_EQ(classic.encoding, Encoding::natural);
  EXPECT_EQ(classic.mutation_rate, 0.1);
  EXPECT_EQ(classic.mutation_sigma, 0.05);
  EXPECT_EQ(classic.elites, 1);
  EXPECT_EQ(classic.population, defaults.population);
  EXPECT_FALSE(defaults.target_fitness.has_value());

  const GaSettings from_file = load_ga_settings_file(ga_yaml);
  EXPECT_EQ(canonical_settings_text(from_file), canonical_settings_text(defaults));
  EXPECT_EQ(from_file, defaults);
  EXPECT_EQ(load_default_ga_settings(), defaults);
  // The embedded copy is the shipped file, byte for byte.
  EXPECT_EQ(default_ga_settings_text(), read_whole_file(ga_yaml));
  // The file sets every key (so it documents them all).
  for (const auto& key : ga_setting_keys())
    EXPECT_NE(default_ga_settings_text().find("\n" + key + ":"), std::string::npos) << key;
}

TEST(GaSettings, SetOverridesTheFileAndLeavesOtherKeysForOtherReaders) {
  Overrides overrides({"population=20", "generations=10", "trials=4", "duration=900", "crossover=sbx",
                       "target_fitness=-0.5"});
  const GaSettings settings = load_ga_settings_file(ga_yaml, &overrides);
  EXPECT_EQ(settings.population, 20);
  EXPECT_EQ(settings.generations, 10);
  EXPECT_EQ(settings.trials, 4);
  EXPECT_EQ(settings.crossover, Crossover::sbx);
  EXPECT_EQ(settings.target_fitness, -0.5);
  // duration belongs to the scenario: still unused, so the caller can refuse it if nobody takes it.
  const std::string message = input_error_of([&] { overrides.reject_unused(ga_setting_keys()); });
  EXPECT_NE(message.find("duration"), std::string::npos) << message;
  EXPECT_NE(message.find("population"), std::string::npos) << message;  // lists the known keys
}

TEST(GaSettings, BadValueNamesTheFileLineAndExpectation) {
  const std::string path = write_temporary("bad_value", "population: 50\nmutation_rate: 1.5\n");
  const std::string message = input_error_of([&] { load_ga_settings_file(path); });
  EXPECT_NE(message.find(path + ":2"), std::string::npos) << message;
  EXPECT_NE(message.find("mutation_rate"), std::string::npos) << message;
  EXPECT_NE(message.find("[0, 1]"), std::string::npos) << message;

  const std::string word = write_temporary("bad_word", "trials: many\n");
  const std::string word_message = input_error_of([&] { load_ga_settings_file(word); });
  EXPECT_NE(word_message.find(word + ":1"), std::string::npos) << word_message;
  EXPECT_NE(word_message.find("whole number"), std::string::npos) << word_message;

  const std::string crossover = write_temporary("bad_crossover", "\n\ncrossover: blend\n");
  const std::string crossover_message = input_error_of([&] { load_ga_settings_file(crossover); });
  EXPECT_NE(crossover_message.find(crossover + ":3"), std::string::npos) << crossover_message;
  EXPECT_NE(crossover_message.find("uniform, blx_alpha, sbx"), std::string::npos) << crossover_message;
}

TEST(GaSettings, CrossFieldRangesFollowThePopulation) {
  const std::string path = write_temporary("elites", "population: 10\nelites: 10\n");
  const std::string message = input_error_of([&] { load_ga_settings_file(path); });
  EXPECT_NE(message.find(path + ":2"), std::string::npos) << message;
  EXPECT_NE(message.find("[0, 9]"), std::string::npos) << message;

  // Through --set, the error names the --set.
  Overrides tournament({"population=20", "tournament=30"});
  const std::string tournament_message = input_error_of([&] { load_default_ga_settings(&tournament); });
  EXPECT_NE(tournament_message.find("--set tournament=30"), std::string::npos) << tournament_message;
  EXPECT_NE(tournament_message.find("[1, 20]"), std::string::npos) << tournament_message;
}

// Paper cut 3 (issue 33): `evolve --set population=4` was refused as
// "params/ga.yaml:20: 'elites' must be ... in [0, 3]", blaming a file the user
// never touched; the error now names the --set that moved the bound.
TEST(GaSettings, ABoundMovedByASetPopulationNamesThatSet) {
  Overrides small({"population=4"});
  const std::string message = input_error_of([&] { load_default_ga_settings(&small); });
  EXPECT_NE(message.find("--set population=4"), std::string::npos) << message;
  EXPECT_NE(message.find("'elites'"), std::string::npos) << message;
  EXPECT_NE(message.find("--set elites=3"), std::string::npos) << message;
}

TEST(GaSettings, UnknownKeyNamesTheFileLineAndSuggests) {
  const std::string path = write_temporary("unknown", "population: 50\nmutaton_rate: 0.2\n");
  const std::string message = input_error_of([&] { load_ga_settings_file(path); });
  EXPECT_NE(message.find(path + ":2"), std::string::npos) << message;
  EXPECT_NE(message.find("unknown key 'mutaton_rate'"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean 'mutation_rate'"), std::string::npos) << message;
}

TEST(GaSettings, MissingFileIsAClearError) {
  const std::string message = input_error_of([] { load_ga_settings_file("/nonexistent/ga.yaml"); });
  EXPECT_NE(message.find("/nonexistent/ga.yaml"), std::string::npos) << message;
}

TEST(GaSettings, CanonicalTextRoundTripsBitExactly) {
  GaSettings settings;
  settings.population = 37;
  settings.mutation_rate = 0.1 + 0.2;  // not a short decimal
  settings.mutation_sigma = 1.0 / 3.0;
  settings.target_fitness = -1e-300;
  settings.crossover = Crossover::blx_alpha;
  settings.wall_time_limit = 12.5;
  settings.seed = 18446744073709551615ULL;
  const GaSettings parsed = load_ga_settings_text(canonical_settings_text(settings), "canonical");
  EXPECT_EQ(parsed, settings);
  EXPECT_EQ(canonical_settings_text(parsed), canonical_settings_text(settings));
}

}  // namespace
}  // namespace forage::ga
