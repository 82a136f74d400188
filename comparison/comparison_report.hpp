#pragma once
// The files of a comparison (`forage compare --out DIR`), each written
// atomically (temporary file, fsync, rename):
//   runs.csv          one row per (distribution, algorithm, run), the columns
//                     of docs/outputs.md, provenance in '#' lines first
//   deliveries_by_minute.csv  cumulative deliveries at the end of every
//                     minute of every run (long format)
//   summary.json      per distribution and algorithm: n, mean, SD, bootstrap
//                     95% CI, median, quartiles, Welch, paired t and Wilcoxon
//                     against the reference (Holm-adjusted), the difference
//                     of means with its CI; the best algorithm and those
//                     indistinguishable from it; ADMA's strategy share; provenance
//   deliveries_D.png/.svg mean cumulative deliveries over time per algorithm
//                     on distribution D, the runs' interquartile range shaded
//   boxplot_D.png/.svg resources delivered per algorithm on distribution D
//   strategy_share.png/.svg ADMA's CPFA_u share beside the isolated share,
//                     per basic distribution (only when there is one to draw)
//   scenario.yaml     the scenario used, readable by --scenario
//   report.md         the tables and pictures on one page (written last, so
//                     its presence means the set is complete)
#include <string>
#include <utility>
#include <vector>

#include "comparison/comparison.hpp"
#include "evaluators/output_schema.hpp"

namespace forage::evaluators {

// How the comparison was made, for the record.
struct ComparisonRecord {
  std::string scenario_source;  // the --scenario file, or empty for the built-in default
  std::vector<std::pair<std::string, std::string>> settings;  // --set overrides, in order
  sim::Scenario scenario;       // the scenario used (written out in full)
  std::string command;          // a command line that reproduces the run
};

// The provenance every comparison file records (evaluators/output_schema.hpp).
OutputProvenance comparison_provenance(const ComparisonPlan& plan, const ComparisonRecord& record);

std::string comparison_runs_csv(const ComparisonPlan& plan, const ComparisonResults& results,
                                const ComparisonRecord& record);
std::string comparison_minutes_csv(const ComparisonPlan& plan, const ComparisonResults& results,
                                   const ComparisonRecord& record);
std::string comparison_summary_json(const ComparisonPlan& plan, const ComparisonStatistics& statistics,
                                    const StrategyShare& share, const ComparisonRecord& record);
// The tables printed on the terminal: one per distribution, then the strategy share.
std::string comparison_tables(const ComparisonPlan& plan, const ComparisonStatistics& statistics,
                              const StrategyShare& share);
std::string comparison_report_markdown(const ComparisonPlan& plan, const ComparisonStatistics& statistics,
                                       const StrategyShare& share, const ComparisonRecord& record);

// The names of every file a comparison of `plan` writes into its directory.
std::vector<std::string> comparison_file_names(const ComparisonPlan& plan, const StrategyShare& share);
// Every file a comparison may write, for any plan (to clear stale ones under --force).
std::vector<std::string> all_comparison_file_names();

// Writes every file into `directory` (which must exist). Files of a previous
// comparison that this one does not produce (say a box plot of a distribution
// left out this time) are removed, so the directory never mixes two runs;
// other files are left alone. Returns the paths written.
std::vector<std::string> write_comparison_report(const std::string& directory, const ComparisonPlan& plan,
                                                 const ComparisonResults& results,
                                                 const ComparisonStatistics& statistics,
                                                 const StrategyShare& share, const ComparisonRecord& record);

}  // namespace forage::evaluators
