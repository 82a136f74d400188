// ADMA (docs/model.md section 6): the response threshold P = s^2 / (s^2 + theta^2) at
// both decision points, checked against the decisions a World records; n = 0
// always gives CPFA_u; a robot on CPFA_c keeps it at decision point 2.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "sim/cpfa_controller.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"
#include "sim/world.hpp"

namespace forage::sim {
namespace {

AdmaSettings shipped_adma() {
  const auto file = load_strategy(std::string(FORAGE_SOURCE_DIR) + "/params/adma.yaml");
  return std::get<AdmaSettings>(file.strategy);
}

// A small, busy scenario: many pickups and nest visits per simulated minute.
Scenario busy_scenario() {
  Scenario s;
  s.robots = 12;
  s.arena_size = 8.0;
  s.resources = 400;
  s.duration = 600.0;
  return s;
}

// Every decision recorded over `seeds` runs, run after run.
std::vector<std::vector<Decision>> decisions_of(const AdmaSettings& settings, Distribution distribution, int seeds) {
  std::vector<std::vector<Decision>> runs;
  for (int seed = 1; seed <= seeds; ++seed) {
    World world(busy_scenario(), Strategy{settings}, distribution, static_cast<std::uint64_t>(seed));
    world.record_decisions(true);
    world.run_to_end();
    runs.push_back(world.decisions());
  }
  return runs;
}

struct Tally {
  int draws = 0;
  int clustered = 0;
};

// For each stimulus value with enough draws, the observed CPFA_c share is
// within 4 binomial standard errors of the formula. Returns how many stimulus
// values were checked.
int expect_shares_match(const std::map<int, Tally>& tallies, double threshold, const std::string& what) {
  int checked = 0;
  for (const auto& [stimulus, tally] : tallies) {
    if (tally.draws < 40) continue;
    const double p = response_probability(stimulus, threshold);
    const double observed = double(tally.clustered) / tally.draws;
    const double sigma = std::sqrt(p * (1 - p) / tally.draws);
    if (p == 0.0 || p == 1.0) {
      EXPECT_EQ(observed, p) << what << " stimulus " << stimulus;
    } else {
      EXPECT_NEAR(observed, p, 4 * sigma) << what << " stimulus " << stimulus << ": " << tally.clustered << " of "
                                          << tally.draws << " chose CPFA_c, formula " << p;
    }
    ++checked;
  }
  return checked;
}

TEST(Adma, ResponseProbabilityIsTheThresholdFormula) {
  EXPECT_DOUBLE_EQ(response_probability(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(response_probability(1, 1), 0.5);
  EXPECT_DOUBLE_EQ(response_probability(3, 1), 0.9);  // docs/model.md: 3 remaining resources -> CPFA_c 90% of the time
  EXPECT_DOUBLE_EQ(response_probability(2, 3), 4.0 / 13.0);
  EXPECT_DOUBLE_EQ(response_probability(5, 0), 1.0);
  EXPECT_DOUBLE_EQ(response_probability(0, 0), 0.0);  // documented: 0 when s = theta = 0
}

TEST(Adma, ShippedSettingsAreTheSpecDefaults) {
  const auto adma = shipped_adma();
  EXPECT_DOUBLE_EQ(adma.pickup_threshold, 1.0);  // docs/model.md: default theta_1 = 1
  EXPECT_DOUBLE_EQ(adma.uniform_strategy.uninformed_search_variation, 0.0395);   // CPFA_u
  EXPECT_DOUBLE_EQ(adma.clustered_strategy.uninformed_search_variation, 0.2401);  // CPFA_c
}

// Decision point 1 against P(n; theta_1) for the shipped theta_1 = 1 and for
// theta_1 = 2.5, which spreads the probabilities over more values of n.
TEST(Adma, PickupChoicesMatchTheResponseThreshold) {
  for (const double threshold : {1.0, 2.5}) {
    SCOPED_TRACE(testing::Message() << "theta_1 = " << threshold);
    AdmaSettings settings = shipped_adma();
    settings.pickup_threshold = threshold;
    std::map<int, Tally> tallies;
    for (const auto distribution : {Distribution::powerlaw, Distribution::clustered, Distribution::uniform})
      for (const auto& run : decisions_of(settings, distribution, 6))
        for (const Decision& d : run) {
          if (d.point != DecisionPoint::pickup) continue;
          Tally& tally = tallies[static_cast<int>(d.stimulus)];
          ++tally.draws;
          tally.clustered += d.choice == StrategyChoice::clustered;
        }
    const int checked = expect_shares_match(tallies, threshold, "pickup");
    EXPECT_GE(checked, 4) << "too few stimulus values with enough draws";
    ASSERT_GE(tallies[0].draws, 100) << "too few pickups of isolated resources";
    // n = 0 always gives CPFA_u.
    EXPECT_EQ(tallies[0].clustered, 0);
    // Over all draws: pooled expected vs observed, a sharper check of the formula's shape.
    double expected = 0, variance = 0;
    int observed = 0;
    for (const auto& [stimulus, tally] : tallies) {
      const double p = response_probability(stimulus, threshold);
      expected += tally.draws * p;
      variance += tally.draws * p * (1 - p);
      observed += tally.clustered;
    }
    EXPECT_NEAR(observed, expected, 4 * std::sqrt(variance));
  }
}

// Decision point 2: a robot on CPFA_u switches with P(m; theta_2); a robot on
// CPFA_c keeps it. The strategy a robot held before a decision is the choice
// of its previous recorded decision (CPFA_u before its first).
TEST(Adma, NestDecisionsSwitchByTheThresholdAndCpfaCIsKept) {
  for (const double threshold : {1.0, 4.0}) {
    SCOPED_TRACE(testing::Message() << "theta_2 = " << threshold);
    AdmaSettings settings = shipped_adma();
    settings.nest_threshold = threshold;
    std::map<int, Tally> from_uniform;
    int kept = 0, nest_after_clustered = 0, pickups_after_clustered = 0;
    for (const auto distribution : {Distribution::powerlaw, Distribution::clustered, Distribution::uniform})
      for (const auto& run : decisions_of(settings, distribution, 6)) {
        std::map<int, StrategyChoice> held;  // robot -> strategy before its next decision
        std::map<int, std::int64_t> last_tick;
        for (const Decision& d : run) {
          ASSERT_GE(d.tick, last_tick[d.robot]) << "decisions out of time order";
          last_tick[d.robot] = d.tick;
          const auto before = held.count(d.robot) ? held[d.robot] : StrategyChoice::uniform;
          if (d.point == DecisionPoint::nest) {
            if (before == StrategyChoice::clustered) {
              ++nest_after_clustered;
              EXPECT_EQ(d.choice, StrategyChoice::clustered)
                  << "robot " << d.robot << " at tick " << d.tick << " left CPFA_c at the nest";
              kept += d.choice == StrategyChoice::clustered;
            } else {
              Tally& tally = from_uniform[static_cast<int>(d.stimulus)];
              ++tally.draws;
              tally.clustered += d.choice == StrategyChoice::clustered;
            }
          } else if (before == StrategyChoice::clustered) {
            ++pickups_after_clustered;  // decision point 1 may go back to CPFA_u
          }
          held[d.robot] = d.choice;
        }
      }
    EXPECT_GT(nest_after_clustered, 100) << "the stickiness check saw too few nest visits on CPFA_c";
    EXPECT_EQ(kept, nest_after_clustered);
    EXPECT_GT(pickups_after_clustered, 0);
    EXPECT_GE(expect_shares_match(from_uniform, threshold, "nest"), 2);
  }
}

TEST(Adma, EveryRobotStartsOnCpfaUAndPlainCpfaRecordsNothing) {
  // Before its first decision a robot runs CPFA_u: with theta_1 = theta_2 huge
  // nobody ever switches, so every decision is CPFA_u.
  AdmaSettings never = shipped_adma();
  never.pickup_threshold = 1e9;
  never.nest_threshold = 1e9;
  World adma(busy_scenario(), Strategy{never}, Distribution::clustered, 3);
  adma.record_decisions(true);
  adma.run_to_end();
  ASSERT_FALSE(adma.decisions().empty());
  for (const Decision& d : adma.decisions()) EXPECT_EQ(d.choice, StrategyChoice::uniform);
  EXPECT_EQ(adma.result().clustered_strategy_choices, 0);
  EXPECT_EQ(adma.result().uniform_strategy_choices, static_cast<int>(adma.decisions().size()));

  World cpfa(busy_scenario(), Strategy{never.uniform_strategy}, Distribution::clustered, 3);
  cpfa.record_decisions(true);
  cpfa.run_to_end();
  EXPECT_TRUE(cpfa.decisions().empty());
}

TEST(Adma, RecordedCountsMatchTheRunResult) {
  World world(busy_scenario(), Strategy{shipped_adma()}, Distribution::powerlaw, 5);
  world.record_decisions(true);
  world.run_to_end();
  int uniform = 0, clustered = 0;
  for (const Decision& d : world.decisions()) (d.choice == StrategyChoice::uniform ? uniform : clustered)++;
  EXPECT_EQ(world.result().uniform_strategy_choices, uniform);
  EXPECT_EQ(world.result().clustered_strategy_choices, clustered);
  EXPECT_GT(clustered, 0);
}

}  // namespace
}  // namespace forage::sim
