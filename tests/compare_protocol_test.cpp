// The comparison protocol as a library (comparison/comparison.hpp): large slices,
// paired seeds per run, statistics against ADMA, ADMA's strategy share, and
// name-list parsing. No pictures are drawn here (see compare_command_test).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <string>
#include <vector>

#include "analysis/statistics.hpp"
#include "core/input_error.hpp"
#include "comparison/comparison.hpp"
#include "sim/strategy_library.hpp"
#include "comparison/comparison_report.hpp"
#include "evaluators/strategy_evaluation.hpp"
#include "evaluators/trial_runner.hpp"

namespace forage::evaluators {
namespace {

sim::Scenario reduced() {
  sim::Scenario s;
  s.duration = 300;
  s.robots = 6;
  s.resources = 100;
  s.arena_size = 8;
  return s;
}

ComparisonPlan plan_of(std::vector<sim::Distribution> distributions, std::vector<std::string> names, int runs) {
  ComparisonPlan plan;
  plan.distributions = std::move(distributions);
  plan.runs = runs;
  plan.seed = 7;
  for (const auto& name : names) {
    const auto found = sim::find_strategy(name, std::string(FORAGE_SOURCE_DIR) + "/params", "test");
    plan.algorithms.push_back({found.file.name, found.path, found.file.strategy, found.files, found.hashes});
  }
  return plan;
}

// Counts the batches a runner is given and their sizes.
class CountingRunner : public TrialRunner {
 public:
  std::vector<sim::RunResult> run(const sim::Scenario& scenario, const std::vector<TrialTask>& tasks,
                                  const std::function<void()>& on_task_done) override {
    ++batches;
    sizes.push_back(tasks.size());
    return OpenMpTrialRunner(2).run(scenario, tasks, on_task_done);
  }
  int workers() const override { return 2; }
  int batches = 0;
  std::vector<std::size_t> sizes;
};

TEST(CompareProtocol, TrialsGoInFewLargeSlicesOnPairedSeeds) {
  const auto plan = plan_of({sim::Distribution::uniform, sim::Distribution::powerlaw, sim::Distribution::mystery},
                            {"ADMA", "CPFA_u", "DDSA"}, 4);
  CountingRunner runner;
  std::atomic<int> done{0};
  const auto results = run_comparison(reduced(), plan, runner, [&] { ++done; });
  // Slices of at least 4 x workers (the workers stay busy), saved between
  // (what a signal or kill -9 can lose); every trial in exactly one.
  ASSERT_EQ(runner.batches, 5);
  for (std::size_t b = 0; b + 1 < runner.sizes.size(); ++b) EXPECT_EQ(runner.sizes[b], 8u);
  EXPECT_EQ(runner.sizes.back(), 4u);
  ASSERT_EQ(results.runs.size(), 3u * 3u * 4u);
  EXPECT_EQ(done, 36);
  for (std::size_t d = 0; d < 3; ++d)
    for (int r = 0; r < 4; ++r) {
      const auto& first = *results.runs_of(d, 0, plan)[static_cast<std::size_t>(r)];
      EXPECT_EQ(first.distribution, plan.distributions[d]);
      EXPECT_EQ(first.run, r);
      for (std::size_t a = 1; a < 3; ++a) {
        const auto& other = *results.runs_of(d, a, plan)[static_cast<std::size_t>(r)];
        EXPECT_EQ(other.seed, first.seed);  // same seed, so the same placements:
        EXPECT_EQ(other.result.initially_isolated_resources, first.result.initially_isolated_resources);
        EXPECT_STREQ(other.result.placed_distribution, first.result.placed_distribution);
      }
    }
  // Distributions get independent seeds (jumble and mystery would otherwise start alike).
  EXPECT_NE(results.runs_of(0, 0, plan)[0]->seed, results.runs_of(1, 0, plan)[0]->seed);
}

TEST(CompareProtocol, RowsAreReproducedByForageEvaluateWithTheDistributionSeed) {
  const auto plan = plan_of({sim::Distribution::clustered, sim::Distribution::jumble}, {"CPFA_c", "ADMA"}, 3);
  OpenMpTrialRunner runner(2);
  const auto results = run_comparison(reduced(), plan, runner);
  for (std::size_t d = 0; d < 2; ++d)
    for (std::size_t a = 0; a < 2; ++a) {
      const auto expected = evaluate_strategy(reduced(), plan.algorithms[a].strategy, plan.distributions[d], 3,
                                              distribution_seed(plan.seed, plan.distributions[d]), runner);
      const auto runs = results.runs_of(d, a, plan);
      for (std::size_t r = 0; r < 3; ++r) EXPECT_EQ(runs[r]->result.delivery_hash, expected[r].delivery_hash);
    }
  // A distribution's rows do not depend on which others are compared.
  const auto alone = run_comparison(reduced(), plan_of({sim::Distribution::jumble}, {"CPFA_c", "ADMA"}, 3), runner);
  EXPECT_EQ(alone.runs[4].result.delivery_hash, results.runs_of(1, 1, plan)[1]->result.delivery_hash);
}

TEST(CompareProtocol, StatisticsTestEveryAlgorithmAgainstAdmaAndPickTheBest) {
  const auto plan = plan_of({sim::Distribution::uniform, sim::Distribution::clustered}, {"CPFA_u", "ADMA", "CPFA_c"}, 5);
  OpenMpTrialRunner runner(2);
  const auto results = run_comparison(reduced(), plan, runner);
  const auto statistics = compare_statistics(plan, results);
  EXPECT_EQ(statistics.reference, "ADMA");
  EXPECT_EQ(statistics.reference_index, 1u);
  ASSERT_EQ(statistics.distributions.size(), 2u);
  for (std::size_t d = 0; d < 2; ++d) {
    const auto& row = statistics.distributions[d];
    std::vector<std::vector<double>> delivered(3);
    for (std::size_t a = 0; a < 3; ++a)
      for (const auto* run : results.runs_of(d, a, plan)) delivered[a].push_back(run->result.resources_delivered);
    std::size_t best = 0;
    for (std::size_t a = 0; a < 3; ++a) {
      const auto summary = analysis::summarise(delivered[a]);
      EXPECT_EQ(row.algorithms[a].algorithm, plan.algorithms[a].name);
      EXPECT_DOUBLE_EQ(row.algorithms[a].delivered.mean, summary.mean);
      EXPECT_DOUBLE_EQ(row.algorithms[a].delivered.ci95_low, summary.ci95_low);
      if (a == 1) {
        EXPECT_FALSE(row.algorithms[a].against_reference.has_value());
      } else {
        ASSERT_TRUE(row.algorithms[a].against_reference.has_value());
        const auto welch = analysis::welch_t_test(delivered[a], delivered[1]);
        EXPECT_DOUBLE_EQ(row.algorithms[a].against_reference->p_two_tailed, welch.p_two_tailed);
        EXPECT_DOUBLE_EQ(row.algorithms[a].against_reference->t, welch.t);
        // The paired tests pair run r with run r (the same seed).
        const auto paired = analysis::paired_t_test(delivered[a], delivered[1]);
        const auto wilcoxon = analysis::wilcoxon_signed_rank(delivered[a], delivered[1]);
        EXPECT_DOUBLE_EQ(row.algorithms[a].paired_t->p_two_tailed, paired.p_two_tailed);
        EXPECT_DOUBLE_EQ(row.algorithms[a].wilcoxon->p_two_tailed, wilcoxon.p_two_tailed);
        EXPECT_GE(row.algorithms[a].wilcoxon_holm, wilcoxon.p_two_tailed);  // Holm never lowers a p
        EXPECT_DOUBLE_EQ(row.algorithms[a].difference->mean_difference, paired.mean_difference);
      }
      // The bootstrap interval stays within the data.
      EXPECT_GE(row.algorithms[a].bootstrap_ci95.low, summary.min);
      EXPECT_LE(row.algorithms[a].bootstrap_ci95.high, summary.max);
      if (summary.mean > analysis::summarise(delivered[best]).mean) best = a;
    }
    EXPECT_EQ(row.best, best);
    // The family of two comparisons against ADMA, Holm-adjusted by hand.
    const std::vector<double> raw = {row.algorithms[0].wilcoxon->p_two_tailed, row.algorithms[2].wilcoxon->p_two_tailed};
    const double low = std::min(raw[0], raw[1]), high = std::max(raw[0], raw[1]);
    const double adjusted_low = std::min(1.0, 2 * low), adjusted_high = std::max(adjusted_low, high);
    EXPECT_DOUBLE_EQ(std::min(row.algorithms[0].wilcoxon_holm, row.algorithms[2].wilcoxon_holm), adjusted_low);
    EXPECT_DOUBLE_EQ(std::max(row.algorithms[0].wilcoxon_holm, row.algorithms[2].wilcoxon_holm), adjusted_high);
    // Indistinguishable from the best: exactly those with Holm p >= alpha against it.
    for (std::size_t a = 0; a < 3; ++a) {
      const bool listed = std::find(row.indistinguishable_from_best.begin(), row.indistinguishable_from_best.end(),
                                    a) != row.indistinguishable_from_best.end();
      EXPECT_EQ(listed, a != row.best && row.algorithms[a].wilcoxon_against_best_holm >= statistics.alpha) << a;
    }
  }
  // The printed tables say "—" for the reference's own p value.
  const auto tables = comparison_tables(plan, statistics, strategy_share(plan, results));
  EXPECT_NE(tables.find("\u2014"), std::string::npos);
  EXPECT_NE(tables.find("Welch p"), std::string::npos);
  EXPECT_NE(tables.find("Wilcoxon"), std::string::npos);
  EXPECT_NE(tables.find("indistinguishable"), std::string::npos);
}

TEST(CompareProtocol, StrategySharePoolsAdmaDecisionsAndIsolatedResources) {
  const auto plan = plan_of({sim::Distribution::jumble, sim::Distribution::clustered, sim::Distribution::uniform},
                            {"CPFA_u", "ADMA"}, 3);
  OpenMpTrialRunner runner(2);
  const auto results = run_comparison(reduced(), plan, runner);
  const auto share = strategy_share(plan, results);
  EXPECT_TRUE(share.omitted_because.empty());
  ASSERT_EQ(share.rows.size(), 2u);  // jumble is not a basic distribution
  EXPECT_EQ(share.rows[0].distribution, sim::Distribution::clustered);
  EXPECT_EQ(share.rows[1].distribution, sim::Distribution::uniform);
  int uniform = 0, decisions = 0, isolated = 0;
  for (const auto* run : results.runs_of(2, 1, plan)) {
    uniform += run->result.uniform_strategy_choices;
    decisions += run->result.uniform_strategy_choices + run->result.clustered_strategy_choices;
    isolated += run->result.initially_isolated_resources;
  }
  EXPECT_EQ(share.rows[1].uniform_strategy_share.successes, static_cast<std::size_t>(uniform));
  EXPECT_EQ(share.rows[1].uniform_strategy_share.trials, static_cast<std::size_t>(decisions));
  EXPECT_EQ(share.rows[1].isolated_resources.successes, static_cast<std::size_t>(isolated));
  EXPECT_EQ(share.rows[1].isolated_resources.trials, 300u);
  EXPECT_EQ(share.rows[0].isolated_resources.successes, 0u);

  const auto without = plan_of({sim::Distribution::uniform}, {"CPFA_u", "DDSA"}, 2);
  EXPECT_FALSE(strategy_share(without, run_comparison(reduced(), without, runner)).omitted_because.empty());
  const auto only_mixed = plan_of({sim::Distribution::mystery}, {"ADMA"}, 2);
  EXPECT_FALSE(strategy_share(only_mixed, run_comparison(reduced(), only_mixed, runner)).omitted_because.empty());
}

TEST(CompareProtocol, NameListsAreCheckedAndCanonical) {
  const std::vector<std::string> known = {"ADMA", "CPFA_u", "CPFA_c", "CPFA_p", "CPFA_j", "CPFA_m", "DDSA"};
  EXPECT_EQ(parse_name_list("adma, cpfa_U,DDSA", known, "--algorithms"),
            (std::vector<std::string>{"ADMA", "CPFA_u", "DDSA"}));
  EXPECT_THROW(parse_name_list("ADMA,,DDSA", known, "--algorithms"), InputError);
  EXPECT_THROW(parse_name_list("ADMA,ADMA", known, "--algorithms"), InputError);
  EXPECT_THROW(parse_name_list("", known, "--algorithms"), InputError);
  try {
    parse_name_list("ADMA,CPFA_q", known, "--algorithms");
    FAIL() << "CPFA_q was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("CPFA_q"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("--algorithms"), std::string::npos) << error.what();
  }
}

TEST(CompareProtocol, RefusesPlansTooSmallForStatistics) {
  OpenMpTrialRunner runner(1);
  EXPECT_THROW(run_comparison(reduced(), plan_of({sim::Distribution::uniform}, {"ADMA"}, 1), runner),
               std::invalid_argument);
  EXPECT_THROW(run_comparison(reduced(), plan_of({}, {"ADMA"}, 3), runner), std::invalid_argument);
}

}  // namespace
}  // namespace forage::evaluators
