#pragma once
// `forage adma-study --out DIR`: does ADMA's flexibility hold under every
// reading of the paper (docs/model.md section 6, "Readings")? For each
// reading, each library (the published sets in params/, the evolved ones in
// params/evolved/) and each calibration objective (worst-ratio, shares), ADMA
// is calibrated; then, per library, every calibrated ADMA, the five CPFA sets
// and DDSA are compared on all five distributions, and the table says, per
// ADMA, its mean as a fraction of the best non-ADMA algorithm's.
//
//   DIR/study.yaml                 the settings; a second start must match them
//   DIR/readings/L/R.yaml          reading R over library L's CPFA_u and CPFA_c
//   DIR/calibrate/L/R/O/           `forage calibrate --objective O` of it
//   DIR/specialists/L/             the specialists' re-scoring runs, made by
//                                  the library's first calibration and read by
//                                  the others (same seeds, same results;
//                                  experiments/shared_specialist_runs.hpp)
//   DIR/compare/L/                 `forage compare` (resumable the same way)
//   DIR/table.csv, DIR/table.md    per library, objective, reading, distribution:
//                                  ADMA's mean / the best non-ADMA algorithm's
//                                  mean, its paired bootstrap 95% CI, the
//                                  Wilcoxon signed-rank p against that best,
//                                  Holm-adjusted over the ADMAs of the library
//                                  on the distribution, ADMA's CPFA_u share
//   DIR/ratio_to_best_L_O.png/.svg the ratio per distribution, one line a reading
//   DIR/report.md                  all of it on one page, with the verdict
//                                  (kAdmaWithinBest), written last
//
// Every stage is the resumable directory of its command, so the study
// survives Ctrl-C or kill -9 and a restart continues where it stopped.
#include <cstdint>
#include <string>
#include <vector>

#include "experiments/adma_calibration.hpp"
#include "ga/settings.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"

namespace forage::experiments {

// A reading of the paper with the thresholds its calibration starts from.
struct AdmaReading {
  const char* name;
  const char* description;
  sim::AdmaSettings settings;  // reading and starting thresholds; no CPFA sets
};
// today (s^2 / (s^2 + theta^2), survey reach, active trails, CPFA_c kept),
// steep (the hill with n fitted), gate, radius (decision point 1's radius
// fitted), recent (trails of the last 120 s; decision point 2 may return to CPFA_u).
const std::vector<AdmaReading>& adma_readings();

struct AdmaStudyLibrary {
  std::string name;       // "published", "evolved"
  std::string directory;  // holding CPFA_u, CPFA_c, CPFA_p, CPFA_j, CPFA_m
};

struct AdmaStudyRequest {
  std::string directory;
  std::vector<AdmaStudyLibrary> libraries;
  std::string ddsa;  // the DDSA strategy file
  std::vector<std::string> readings;  // names from adma_readings(), in order
  std::vector<CalibrationObjective> objectives = {CalibrationObjective::worst_ratio, CalibrationObjective::shares};
  CalibrationConfig calibration;  // GA, scenario, runs; the objective is set per stage
  int compare_runs = 100;
  std::uint64_t seed = 1;
  int threads = 0;
  std::string command;
};

// One stage of the study as its directory holds it.
struct AdmaStudyStage {
  std::string name;   // "calibrate/published/today/ratio", "specialists/published", "compare/published"
  std::string state;  // "done", "to do", "generation 3/20 saved", "12 of 8,000 trials done"
  std::int64_t trials = 0;       // in all (a calibration's: an upper bound)
  std::int64_t trials_left = 0;  // from what the directory holds
};
// Every stage in the order the study runs them (a library's shared
// specialists' runs are made inside its first calibration's re-scoring, and
// listed after its calibrations). Reads the directory, writes nothing.
std::vector<AdmaStudyStage> adma_study_plan(const AdmaStudyRequest& request);
// Trials the study has left: the plan's sum.
std::int64_t adma_study_trials_left(const AdmaStudyRequest& request);
// Wall seconds per trial the study's calibrations have measured so far (their
// GA clocks over their GA trials), 0 when none has saved a generation.
double adma_study_measured_pace(const AdmaStudyRequest& request);
// CPU seconds one trial of the default scenario (24 robots, 3600 s simulated)
// took on one core of the project's machine (issue 30's note: two paper-scale
// CPFA trials in 0.33 s of user CPU, the model of December 2026); the dry
// run's pace when neither --pace nor a measurement is there, scaled by
// robots x simulated seconds.
inline constexpr double kReferenceTrialSeconds = 0.17;
// InputError (nothing written) when the directory holds something other than
// a study of these settings.
void check_adma_study_directory(const AdmaStudyRequest& request);
// "key: value" lines of every setting (study.yaml, compared on restart).
std::string adma_study_settings_text(const AdmaStudyRequest& request);

struct AdmaStudyOutcome {
  bool interrupted = false;
  std::string report;  // DIR/report.md when complete
};
// InputError (nothing written) for a directory holding something else or a
// study of other settings; then every unfinished stage in order.
AdmaStudyOutcome run_adma_study(const AdmaStudyRequest& request);

// ADMA's flexibility holds under a reading (for a library and objective)
// when its mean is at least 1 - kAdmaWithinBest of the best non-ADMA
// algorithm's on every distribution: the issue's "within a few percent of the
// best everywhere", as report.md's verdict says it.
inline constexpr double kAdmaWithinBest = 0.05;

// One row of the table.
struct AdmaStudyRow {
  std::string library, objective, reading, distribution;
  double adma_mean = 0, best_mean = 0, ratio = 0;
  std::string best;
  analysis::Interval ratio_ci95;
  double p_value = 1, p_holm = 1;
  analysis::Share uniform_strategy_share;
  // Against the best CPFA set alone (the paper's "the best specialist"; the
  // best above may be DDSA): its name, its mean, ADMA's mean over it.
  std::string best_cpfa;
  double best_cpfa_mean = 0, ratio_to_best_cpfa = 0;
};
// The rows of one library's comparison (its runs.csv text): every ADMA
// strategy named ADMA_<reading>_<objective> against the best of the others.
std::vector<AdmaStudyRow> adma_study_rows(const std::string& runs_csv, const std::string& source,
                                          const std::string& library, std::uint64_t seed);

}  // namespace forage::experiments
