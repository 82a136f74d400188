#pragma once
// `forage reproduce --out DIR`: the whole study in one resumable directory.
//
//   DIR/reproduce.yaml          the study's settings (scale, seed, every stage's
//                               settings); a second start must match it
//   DIR/evolve/D/               `forage evolve` of CPFA_x on D, for the five
//                               distributions (optimisers/evolution_run.hpp)
//   DIR/library/CPFA_x.yaml     the five evolved sets, exported (re-scored on
//                               fresh seeds, with provenance) like `forage export`,
//                               and ADMA.yaml (CPFA_u and CPFA_c of this library,
//                               the paper's thresholds 1 / 1); once calibrated,
//                               ADMA_calibrated.yaml too (the calibration's file,
//                               its paths relative to library/)
//   DIR/calibrate/evolved/      `forage calibrate` of library/ADMA.yaml against
//                               the evolved five; calibrate/published/ the same for
//                               the published ADMA and sets
//   DIR/calibrate/paper-evolved/ `forage calibrate --objective shares` of the
//                               paper reading (readings/evolved/R.yaml, over
//                               library/'s CPFA_u and CPFA_c): ADMA_paper.yaml,
//                               copied to library/; calibrate/paper-published/
//                               the same over the published sets
//   DIR/compare/evolved/        `forage compare` of the calibrated ADMA, the five
//                               CPFA sets and DDSA on all five distributions with
//                               the evolved library; compare/published/ with the
//                               published one
//   DIR/stages.csv              wall seconds of every stage finished, by session
//   DIR/sessions.csv            every session that had work to do: its start
//                               (UTC), forage version and commit, scope and
//                               first stage (a paper-scale study spans many)
//   DIR/report.md               everything on one page (written last)
//
// Every stage keeps its own resumable state (a GA checkpoint per generation, a
// comparison's finished trials), a finished stage is recognised by its last
// file and never run again, so the study survives Ctrl-C or kill -9 anywhere
// and a restart gives the same numbers as an uninterrupted run.
#include <cstdint>
#include <optional>
#include <string>

#include "ga/settings.hpp"
#include "sim/scenario.hpp"

namespace forage::experiments {

enum class Scale { tiny, quick, paper };
Scale parse_scale(const std::string& text);  // InputError naming --scale
const char* scale_name(Scale scale);

// Every stage's settings at a scale (docs/outputs.md, "forage reproduce").
struct ReproductionSettings {
  sim::Scenario scenario;
  ga::GaSettings evolve;
  int rescore_trials = 40;
  int rescore_finalists = 5;
  ga::GaSettings calibrate;
  int calibration_runs = 8;
  int validation_runs = 100;
  int calibration_finalists = 3;
  int compare_runs = 100;
};
ReproductionSettings reproduction_settings(Scale scale, std::uint64_t seed);
// "key: value" lines of every setting (reproduce.yaml, compared on restart).
std::string reproduction_settings_text(Scale scale, std::uint64_t seed);

struct ReproduceRequest {
  std::string directory;
  Scale scale = Scale::quick;
  std::uint64_t seed = 1;
  int threads = 0;
  std::string published_library;  // where ADMA, CPFA_u..CPFA_m and DDSA are found (params/)
  // Run only this distribution's evolution (one task of a cluster job array,
  // tools/cluster/reproduce.sh); the study without it then does the rest.
  std::optional<sim::Distribution> evolve_only;
};

struct ReproduceOutcome {
  bool interrupted = false;
  int stages_run = 0;      // in this session
  int stages_skipped = 0;  // finished before
  std::string report;      // DIR/report.md, when complete
};

// InputError (nothing written) for a directory holding something else or a
// study of other settings. Runs every unfinished stage in order (or only the
// one evolution of `evolve_only`: several of those may run at once on one
// directory); stops at a signal with everything finished kept.
ReproduceOutcome run_reproduction(const ReproduceRequest& request);

// `forage reproduce --out DIR --status`: each stage's state (a GA stage's
// generation and clock), the study's trials done, and an ETA at the pace its
// GA stages kept. Reads only, so it is safe while the study runs; the scale
// and seed are the ones DIR was started with. Before a study starts (no
// reproduce.yaml in DIR) it is the plan of `if_not_started` (its scale and
// seed): every stage, its trials and an ETA on its threads from one trial of
// the study's scenario timed now.
std::string reproduction_status(const ReproduceRequest& if_not_started);

}  // namespace forage::experiments
