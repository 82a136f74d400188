#pragma once
// Strategy files: what a swarm runs. A CPFA parameter set, the ADMA settings
// (two CPFA sets and two thresholds) or the DDSA settings, each a YAML file
// in `params/` whose `algorithm:` key says which.
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/yaml_reader.hpp"

namespace forage::sim {

// The 7 CPFA parameters (docs/model.md, "CPFA").
struct CpfaParameters {
  double probability_of_switching_to_search = 1.0;  // p_s, per decision period while travelling uninformed
  double probability_of_returning_to_nest = 0.0;    // p_r, per search target reached
  double uninformed_search_variation = 0.0;         // omega, radians
  double rate_of_informed_search_decay = 0.0;       // lambda_id, per search step
  double rate_of_site_fidelity = 0.0;               // lambda_sf
  double rate_of_laying_pheromone = 0.0;            // lambda_lp
  double rate_of_pheromone_decay = 0.0;             // lambda_pd, per second
};

// Parameter names, bounds and order, shared with the GA genome.
struct CpfaParameterInfo {
  const char* key;     // YAML key
  const char* symbol;  // as in the papers
  double low;
  double high;
};
const std::vector<CpfaParameterInfo>& cpfa_parameter_info();
std::vector<double> to_vector(const CpfaParameters& parameters);
CpfaParameters cpfa_from_vector(const std::vector<double>& values);

// How a stimulus s and a threshold theta give the probability of taking
// CPFA_c (docs/model.md section 6, "Readings").
enum class AdmaResponse : std::uint8_t {
  hill,  // s^n / (s^n + theta^n), n = response_exponent (today's reading: n = 2)
  gate,  // theta when s is above the decision point's count, else 0
};

// ADMA (docs/model.md, "ADMA"). The defaults are today's reading.
struct AdmaSettings {
  CpfaParameters uniform_strategy;    // CPFA_u, every robot starts on it
  CpfaParameters clustered_strategy;  // CPFA_c
  std::string uniform_strategy_file;
  std::string clustered_strategy_file;
  double pickup_threshold = 1.0;  // theta_1, stimulus: resources left near the pickup
  double nest_threshold = 1.0;    // theta_2, stimulus: active pheromone trails
  AdmaResponse response = AdmaResponse::hill;
  double response_exponent = 2.0;  // n (hill)
  double pickup_count = 0.0;       // gate: decision point 1 needs more resources than this
  double nest_count = 0.0;         // gate: decision point 2 needs more trails than this
  double pickup_radius = 0.0;      // m, decision point 1's region; 0: the survey's reach (survey_radius)
  double nest_window = 0.0;        // s, decision point 2 counts trails laid this recently; 0: every active trail
  bool nest_returns_to_uniform = false;  // decision point 2 may send a robot on CPFA_c back to CPFA_u
};
// The reading's settings as ADMA-file lines, only those that differ from
// today's reading (empty for today's), each ending in a newline.
std::string adma_reading_yaml(const AdmaSettings& settings);

// DDSA, with the motion settings of DDSA-ARGoS's experiments (docs/model.md, "DDSA").
struct DdsaSettings {
  double searcher_gap = 0.18;       // m between neighbouring spiral passes
  int circuits = 5;                 // spiral circuits before a robot stops
  int ticks_per_second = 32;        // DDSA-ARGoS's clock: its 1 cm tolerance needs drive steps under 1 cm
  double arrival_tolerance = 0.01;  // m
  double heading_tolerance = 0.05;  // rad
};

using Strategy = std::variant<CpfaParameters, AdmaSettings, DdsaSettings>;

// Where an evolved set came from (recorded by `forage export`).
struct Provenance {
  std::string distribution;
  std::string scenario;
  std::string seed;
  std::string generation;
  std::string fitness;  // its score during the evolution
  std::string source;
  // Re-scored on fresh seeds when the evolution stopped (empty before).
  std::string rescored_mean;
  std::string rescored_ci95_low;
  std::string rescored_ci95_high;
  std::string rescored_trials;
  std::string rescored_seed;  // trial t used derive_seed(rescored_seed, t)
};

struct StrategyFile {
  std::string name;         // e.g. CPFA_u
  std::string evolved_for;  // a distribution name, or empty
  Strategy strategy;
  std::optional<Provenance> provenance;
};

// Reads a strategy file; ADMA's strategy files are resolved relative to it.
StrategyFile load_strategy(const std::string& path);
// The YAML text of a CPFA strategy file (what `forage export` writes).
std::string cpfa_strategy_to_yaml(const std::string& name, const std::string& evolved_for,
                                  const CpfaParameters& parameters, const std::optional<Provenance>& provenance);
// The YAML text of an ADMA strategy file naming its two CPFA files (paths as
// given: relative ones are read relative to the ADMA file).
// An ADMA file of `settings`' thresholds and reading (its CPFA sets named by the given paths).
std::string adma_strategy_to_yaml(const std::string& name, const std::string& uniform_strategy_file,
                                  const std::string& clustered_strategy_file, const AdmaSettings& settings);
const char* algorithm_name(const Strategy& strategy);  // "cpfa", "adma" or "ddsa"

}  // namespace forage::sim
