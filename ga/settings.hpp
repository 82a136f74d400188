#pragma once
// The GA's settings (docs/model.md section 7), read from a YAML file such as
// params/ga.yaml with `--set key=value` overrides. Defaults live in one place:
// GaSettings' constructor, which params/ga.yaml must match (a test checks it).
#include <array>
#include <cstdint>
#include <string_view>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/yaml_reader.hpp"
#include "ga/operators.hpp"

namespace forage::ga {

// Where variation happens: `natural` works on the genes' own values and draws
// the first generation by each gene's InitialDraw (docs/model.md section 4); `scaled` works on
// the search coordinates of GenomeSpec::to_unit (logarithmic near a gene's low
// bound when it has a knee) and draws the first generation uniformly in them.
enum class Encoding { natural, scaled };
inline constexpr std::array<std::string_view, 2> encoding_names{"natural", "scaled"};
// `fixed`: every child mutates with mutation_sigma. `self_adaptive`: every
// individual carries its own step size (starting at mutation_sigma); a child's
// is the geometric mean of its parents' times exp(N(0, 1) / sqrt(genes)),
// kept within [0.001, 0.5], and it mutates with it, so selection tunes it.
enum class Mutation { fixed, self_adaptive };
inline constexpr std::array<std::string_view, 2> mutation_names{"fixed", "self_adaptive"};
// What an elite's fitness is after its re-evaluation: `replace` = the mean of
// this generation's trials only; `accumulate` = the mean of every trial it
// has had, so a contender that survives gets more trials and its estimate
// firms up (and the run's best is its champion, see GaState::best_genome).
enum class EliteScores { replace, accumulate };
inline constexpr std::array<std::string_view, 2> elite_scores_names{"replace", "accumulate"};

// The defaults are set in one place, the constructor (ga/settings.cpp, out of
// line so that tuning them rebuilds one file); params/ga.yaml must match them
// (a test checks it). They follow from `forage bench --optimizers` (README).
struct GaSettings {
  GaSettings();
  int population;                       // individuals per generation
  int generations;                      // generations to run (the count stop criterion)
  int trials;                           // trial seeds per generation; fitness = mean over them
  // Adaptive trials (successive halving within a generation); 0: off, every
  // genome runs every trial. Otherwise every genome starts on the first
  // adaptive_trials of the generation's seeds; after each round the fitter half
  // (at least max(elites, 2)) goes on to twice as many seeds, until `trials`.
  // Only those that finish the race can be elites or parents, so every parent
  // has been scored on all `trials` seeds, while the generation runs far fewer.
  int adaptive_trials;
  int tournament;                       // tournament size k
  Crossover crossover;
  double crossover_rate;                // probability a child is a crossover (else a copy of parent a)
  double mutation_rate;                 // per-gene probability of a Gaussian mutation
  double mutation_sigma;                // mutation SD as a fraction of the gene's (search) range; the start when self-adaptive
  int elites;                           // fittest individuals carried unchanged (and re-evaluated)
  double blx_alpha;                     // BLX-alpha extension (crossover: blx_alpha)
  double sbx_eta;                       // SBX distribution index (crossover: sbx)
  std::optional<double> target_fitness; // stop once the best-so-far fitness reaches it; none: off
  int stall_generations;                // stop after this many generations without improvement; 0: off
  double wall_time_limit;               // seconds of wall time per session (start or resume); 0: off
  std::uint64_t seed;                   // seeds the GA's random number generator
  Encoding encoding;
  Mutation mutation;
  EliteScores elite_scores;
  double immigrants;                    // share of every generation drawn afresh (diversity), in [0, 1)

  // The GA of docs/model.md section 7 as first shipped (natural encoding, fixed
  // mutation 0.1 / 0.05, one elite whose score is replaced, no immigrants),
  // the other settings as given: the benchmark's "ga-classic".
  static GaSettings classic(GaSettings settings);

  CrossoverSettings crossover_settings() const { return {crossover, blx_alpha, sbx_eta}; }
  bool operator==(const GaSettings&) const = default;
};

// Individuals of every generation after the first drawn afresh: floor(immigrants x population).
int immigrant_count(const GaSettings& settings);

// The keys of the GA settings file, in canonical order (for --set messages).
const std::vector<std::string>& ga_setting_keys();

// Reads every GA key from `reader` (ranges checked, cross-checked: elites <
// population, tournament <= population) and refuses unknown keys in the file.
// --set overrides are taken by the reader; overrides it does not know are left
// for other readers (call Overrides::reject_unused at the end).
GaSettings read_ga_settings(YamlReader& reader);
GaSettings load_ga_settings_file(const std::string& path, Overrides* overrides = nullptr);
GaSettings load_ga_settings_text(const std::string& text, const std::string& source, Overrides* overrides = nullptr);
// The built-in defaults (the embedded copy of params/ga.yaml) with overrides:
// the GA runs without any file.
GaSettings load_default_ga_settings(Overrides* overrides = nullptr);
// The embedded default settings text.
const std::string& default_ga_settings_text();

// (key, value) in canonical order; doubles in shortest round-trip form, so
// parsing the text back gives bit-identical settings.
std::vector<std::pair<std::string, std::string>> settings_entries(const GaSettings& settings);
// "key: value\n" lines of settings_entries(): valid YAML, readable by
// load_ga_settings_text(), compared by changed_config_keys().
std::string canonical_settings_text(const GaSettings& settings);

}  // namespace forage::ga
