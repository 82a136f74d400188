#pragma once
// An unfinished comparison, so `forage compare --resume DIR` can finish it to
// exactly the files an uninterrupted run writes.
//
//   DIR/compare_plan.json      what is being compared (written before the first
//                              trial): distributions, algorithms and their
//                              files, runs, seed, the scenario in full, and
//                              the record (command, --scenario, --set)
//   DIR/finished_trials.csv    every trial finished so far, by its index in
//                              the plan's trial order (rewritten atomically
//                              after each slice of trials and on a signal)
// Both go once report.md is written: a complete comparison has neither.
#include <functional>
#include <string>
#include <vector>

#include "comparison/comparison.hpp"
#include "comparison/comparison_report.hpp"

namespace forage::evaluators {

inline constexpr const char* kComparisonPlanFile = "compare_plan.json";
inline constexpr const char* kFinishedTrialsFile = "finished_trials.csv";

std::string comparison_plan_json(const ComparisonPlan& plan, const ComparisonRecord& record);
// Rebuilds the plan and record; the strategies are read again from their
// files, which must still hold what they held (the same content hashes;
// InputError otherwise, as for any damage to the file).
void parse_comparison_plan(const std::string& text, const std::string& source, ComparisonPlan& plan,
                           ComparisonRecord& record);

std::string finished_trials_csv(const ComparisonPlan& plan, const FinishedTrials& finished);
// Rows must name trials of `plan` with their seeds; anything else is an InputError.
FinishedTrials parse_finished_trials(const std::string& text, const std::string& source, const ComparisonPlan& plan);

}  // namespace forage::evaluators

namespace forage::evaluators {

// What run_comparison_directory did.
struct ComparisonDirectoryOutcome {
  bool interrupted = false;        // a signal: the finished trials are saved for --resume
  std::size_t finished_trials = 0;
  std::int64_t trials = 0;
  ComparisonStatistics statistics;  // when complete
  StrategyShare share;
  std::vector<std::string> written;
  double seconds = 0.0;
  int workers = 0;
};

// A comparison in `directory`, the one way `forage compare` and `forage
// reproduce` run one. New (`resuming` false): writes the plan, runs every
// trial. Resuming: reads the plan and the finished trials from `directory`
// (InputError when it holds no unfinished comparison), calls `check` on the
// plan read (feasibility and memory before any trial), runs the rest. Either
// way the finished trials are saved after each slice and on a signal, and a
// complete comparison writes every report file and removes its plan and
// finished trials. The caller holds the directory's lock.
ComparisonDirectoryOutcome run_comparison_directory(
    const std::string& directory, ComparisonPlan& plan, ComparisonRecord& record, bool resuming, int threads,
    const std::function<void(const ComparisonPlan&, const ComparisonRecord&)>& check = {});

}  // namespace forage::evaluators
