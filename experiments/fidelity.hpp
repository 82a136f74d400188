#pragma once
// `forage fidelity`: forage against ARGoS, cell by cell. A cell is one
// strategy on one distribution in one scenario; ARGoS's scores come from the
// CSV that tools/argos/run_cells.py writes, each row with the scenario it ran,
// forage's from its own trials on that scenario. Runs of different scenarios
// are never pooled. Per cell: both means, SDs, 95% CIs and sample sizes, the ratio
// forage / ARGoS, Welch's p and whether forage is within +-10% of ARGoS
// (docs/fidelity.md).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "analysis/statistics.hpp"
#include "evaluators/trial_runner.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"

namespace forage::evaluators {

// Where an ARGoS run's resources came from (the CSV's layout column).
enum class ArgosLayout {
  own,     // "own": the plugin placed them, from the run's seed
  forage,  // "forage": the starting resources of forage's trial of `forage evaluate --seed S --trials 1`,
           // S the run's seed (tools/argos/paired_layouts.py): the two runs of a seed share their layout
};
const char* layout_name(ArgosLayout layout);

// One ARGoS run: a row of the CSV
//   cell,algorithm,distribution,scenario,layout,seed,resources_delivered,argos_seconds
// (algorithm is a strategy name such as CPFA_u or ddsa; scenario is "default"
// or the scenario's settings as KEY=VALUE separated by spaces, with
// scenario=FILE for a scenario file, as run_cells.py was given them; layout
// "own" or "forage", above). A CSV without the layout column is all "own".
struct ArgosRun {
  std::string cell;
  std::string algorithm;
  std::string distribution;
  std::string scenario;
  ArgosLayout layout = ArgosLayout::own;
  std::uint64_t seed = 0;
  double resources_delivered = 0.0;
  double argos_seconds = 0.0;  // CPU time of the run; NaN where the CSV left it empty (not recorded)
};

// Reads the CSV; every malformed line is an InputError naming the file and line
// (a missing column, a non-number, a cell whose algorithm or distribution
// changes, the same seed twice in a cell of one scenario and layout, an unknown
// layout, a scenario setting
// forage does not know). Lines starting with '#' are comments.
std::vector<ArgosRun> read_argos_runs(const std::string& path);

// The forage scenario of a CSV scenario column ("default", or KEY=VALUE
// settings with an optional scenario=FILE); InputError naming `where`.
sim::Scenario scenario_of_column(const std::string& column, const std::string& where);

// Each cell's ARGoS runs of one scenario and layout (in CSV order). Cells are
// ordered by scenario (the default first, then by swarm size, duration and
// name), then by layout (own first), then by distribution (uniform, clustered,
// powerlaw, jumble, mystery, then any other name), then by algorithm and cell
// name, whatever order the runs finished in.
struct ArgosCell {
  std::string cell;
  std::string algorithm;
  std::string distribution;
  std::string scenario_column;
  sim::Scenario scenario;
  std::vector<std::uint64_t> seeds;
  std::vector<double> delivered;
  ArgosLayout layout = ArgosLayout::own;
};
std::vector<ArgosCell> group_cells(const std::vector<ArgosRun>& runs, const std::string& path);

// What forage runs for a cell.
struct FidelityInput {
  ArgosCell argos;
  sim::StrategyFile strategy;
  sim::Distribution distribution;
  std::vector<std::string> strategy_hashes;  // content_hash of every strategy file read (FoundStrategy)
};

// forage's side of every cell compared so far, kept in the output directory
// (fidelity-trials.csv) so that a comparison that was cut resumes at the cell
// it was running when the same command is given again. A cell's trials are
// reused only by the build that ran them, on the same strategy files,
// scenario, distribution and seeds.
class FidelityTrials {
 public:
  struct Cell {
    std::string key;       // the cell's name and a hash of all its trials depend on
    std::string scenario;  // the reference CSV's scenario column
    std::string strategy;  // its name
    std::string seeds;     // the trials' seeds, in order
    std::vector<double> delivered;
  };
  // Reads what an earlier run kept at `path`, if anything; a file that was
  // edited or damaged is refused with its path and line. `build` tells this
  // build from others (its commit; with uncommitted changes, also a hash of
  // the executable).
  FidelityTrials(std::string path, std::string forage_version, std::string build);
  // The resources delivered by a cell's trials, in task order; nullptr when not kept.
  const std::vector<double>* find(const std::string& key) const;
  // Keeps a cell's trials and rewrites the file (atomically).
  void keep(Cell cell);
  int reused() const { return reused_; }

 private:
  std::string path_, version_, build_;
  std::vector<Cell> cells_;
  mutable int reused_ = 0;
};

struct FidelityCell {
  std::string cell;
  std::string strategy;
  std::string distribution;
  std::string scenario;  // the CSV's scenario column
  ArgosLayout layout = ArgosLayout::own;
  int robots = 0;
  double duration = 0.0;  // seconds
  std::vector<std::uint64_t> argos_seeds;
  std::vector<double> argos;   // ARGoS's resources delivered, one per seed
  std::vector<double> forage;  // forage's, one per trial (on `forage` layouts: per ARGoS seed, in its order)
  analysis::Summary argos_summary;
  analysis::Summary forage_summary;
  double ratio = 0.0;  // forage mean / ARGoS mean
  // The ratio's 95% interval: on own layouts over ARGoS's CI of its mean (forage's
  // far narrower one left out); on shared layouts a bootstrap over the pairs.
  analysis::Interval ratio_ci95;
  // Own layouts: Welch's t-test; shared layouts: the paired t-test. NaN when
  // either side has fewer than 2 values.
  double p = 0.0;
  bool within_tolerance = false;  // |ratio - 1| <= tolerance
};

inline constexpr double kFidelityTolerance = 0.10;

// Runs `trials` forage trials per cell on its scenario (seeds derive_seed(seed,
// t), as forage evaluate) and compares; a cell of `forage` layouts instead
// runs, for each ARGoS seed S, the trial that laid that run's resources
// (forage evaluate --seed S --trials 1) and compares pair by pair. Same
// inputs, same results at any thread count.
// With `kept`, a cell whose trials it holds is not run again, and each cell run is added to it.
std::vector<FidelityCell> compare_with_argos(const std::vector<FidelityInput>& inputs, int trials,
                                             std::uint64_t seed, TrialRunner& runner,
                                             const std::function<void()>& on_trial_done = {},
                                             FidelityTrials* kept = nullptr);

// What made the comparison, written into every output.
struct FidelityProvenance {
  std::string forage_version;
  std::string forage_commit;
  std::string argos_csv;      // path of ARGoS's scores
  std::string default_scenario_yaml;  // what "default" means (scenario_to_yaml)
  int forage_trials = 0;
  std::uint64_t forage_seed = 0;
};

// fidelity.csv: one row per cell, '#' comment lines first with the provenance.
std::string fidelity_csv(const std::vector<FidelityCell>& cells, const FidelityProvenance& provenance);
// fidelity.md: the provenance and a markdown table of the cells.
std::string fidelity_markdown(const std::vector<FidelityCell>& cells, const FidelityProvenance& provenance);
// fidelity.png: per cell, ARGoS's and forage's box side by side.
void fidelity_plot(const std::vector<FidelityCell>& cells, const FidelityProvenance& provenance,
                   const std::string& path_png);
// fidelity-by-swarm-size.png: forage / ARGoS against the number of robots, a
// line per strategy and distribution, over the cells whose scenarios differ
// from the default in robots and duration only; false (nothing written) when
// fewer than two swarm sizes are there.
bool fidelity_swarm_size_plot(const std::vector<FidelityCell>& cells, const FidelityProvenance& provenance,
                              const std::string& path_png);

// "1-20", "1-5 8 10-12": a sorted seed list, runs of consecutive seeds joined.
std::string describe_seeds(std::vector<std::uint64_t> seeds);

}  // namespace forage::evaluators
