#pragma once
// A run directory of `forage evolve` / `forage resume`: what is in it, how a
// run starts, continues and stops, and what it writes after every generation.
//
//   DIR/config.yaml     the resolved configuration (distribution, optimizer, GA
//                       settings, scenario), for people; `forage resume` compares
//                       it with the checkpoint and refuses a changed key unless
//                       --force
//   DIR/checkpoint.bin  the whole GA state, written atomically after every
//                       generation (and once before the first), so a kill at
//                       any moment loses at most the generation in progress
//   DIR/history.csv     one row per generation (ga/history.hpp)
//   DIR/best.yaml       the best genome so far as a CPFA strategy file with
//                       provenance (usable by `forage evaluate` directly)
//   DIR/fitness.png     best and mean fitness per generation
//
// Every check (directory state, checkpoint readable, configuration unchanged)
// happens in prepare_*(), before anything is written; execute() does the work.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ga/algorithm.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"

namespace forage::evaluators {

// Everything that defines an evolution experiment. Its text form (run_config_text)
// is flat "key: value" lines: the GA settings, then distribution, optimizer and
// every scenario setting. GA and scenario keys never collide, which is also what
// lets one --set reach both readers.
struct RunConfig {
  ga::GaSettings ga;
  sim::Scenario scenario;
  sim::Distribution distribution = sim::Distribution::uniform;
  std::string optimizer = "ga";  // "ga" or "nlopt:GN_ESCH" | "nlopt:GN_CRS2_LM" | "nlopt:GN_ISRES"
};

// The optimizer spellings accepted by --optimizer.
const std::vector<std::string>& optimizer_names();
// Throws InputError (naming `where`) for an unknown optimizer.
void check_optimizer(const std::string& optimizer, const std::string& where);

// The GaState context: distribution, optimizer, then the scenario.
std::string run_context(const RunConfig& config);
// == ga::config_text() of a state started with run_context(config).
std::string run_config_text(const RunConfig& config);
// Parses a config text (config.yaml or a checkpoint's config) back; keys it
// lacks take their defaults. Bad values are InputErrors naming `source`.
RunConfig parse_run_config(const std::string& text, const std::string& source);
// Every key of a config text (for unknown-key messages).
std::vector<std::string> run_config_keys();
// config.yaml: a comment header then run_config_text().
std::string run_config_yaml(const RunConfig& config);
// "default scenario" or "default scenario with robots=6, duration=120" (for provenance).
std::string describe_scenario(const sim::Scenario& scenario);

struct RunPaths {
  explicit RunPaths(const std::string& directory);
  std::string directory, config, checkpoint, history, best, fitness_png;
};

struct EvolveRequest {
  std::string directory;
  RunConfig config;
  int threads = 0;
  bool resume = false;  // continue the run in `directory` if it has one
  bool force = false;   // with resume: accept a changed config; without: start over
};

struct ResumeRequest {
  std::string directory;
  std::optional<int> generations;  // new generation count (extends the run)
  int threads = 0;
  bool force = false;  // accept a config.yaml that differs from the checkpoint
};

struct RunOutcome {
  RunPaths paths{""};
  ga::StopReason stop_reason = ga::StopReason::none;
  bool interrupted = false;   // SIGINT/SIGTERM: the last completed generation is saved
  int generations_run = 0;    // in this session
  ga::GaState state;          // the final state
  std::vector<std::string> notes;  // things the user should know (forced config changes, ...)
};

class EvolutionRun {
 public:
  // Validate everything, write nothing. InputError for bad input: a non-empty
  // directory without --resume/--force, an unreadable checkpoint, a changed
  // configuration (naming the keys) without --force, a resume of an NLopt run.
  static EvolutionRun prepare_evolve(const EvolveRequest& request);
  static EvolutionRun prepare_resume(const ResumeRequest& request);

  // Runs to the stop criterion or until SIGINT/SIGTERM (the first finishes the
  // generation in progress and saves it; a second abandons it and exits 130 at
  // once, the previous generation's checkpoint already on disk).
  RunOutcome execute();

  const RunConfig& config() const { return config_; }
  const ga::GaState& state() const { return state_; }
  bool fresh() const { return fresh_; }

 private:
  EvolutionRun(RunPaths paths, RunConfig config, ga::GaState state, int threads, bool fresh, bool start_over);
  void write_outputs(const ga::GaState& state) const;

  RunPaths paths_;
  RunConfig config_;
  ga::GaState state_;
  int threads_ = 0;
  bool fresh_ = true;       // a new run (generation 0)
  bool start_over_ = false; // --force on a directory holding an old run
  std::vector<std::string> notes_;
};

// The best-so-far genome of a state as a strategy file's text, with provenance.
std::string best_strategy_yaml(const std::string& name, const RunConfig& config, const ga::GaState& state,
                               const std::string& source);

// `forage export DIR --name NAME --to FILE`: the run's best genome into a
// strategy file. Refuses (InputError) a missing/corrupt checkpoint, a run with
// no completed generation, and an existing FILE unless `force`.
struct ExportResult {
  std::string path;
  sim::CpfaParameters parameters;
  double fitness = 0.0;
  int generation = 0;
};
ExportResult export_best(const std::string& directory, const std::string& name, const std::string& to, bool force);

// Whether SIGINT/SIGTERM arrived since the handlers were installed (by execute()).
bool interrupt_requested();

}  // namespace forage::evaluators
