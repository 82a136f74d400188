// ADMA's readings (docs/model.md section 6, "Readings"): the ADMA file's
// settings, what each reading does to the decisions a World records, and the
// composition check for every reading: an ADMA that can never choose CPFA_c
// is its CPFA_u, statistically (it draws its decision numbers from the
// robot's stream, so its runs are not CPFA_u's bit for bit).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "core/input_error.hpp"
#include "core/random.hpp"
#include "sim/cpfa_controller.hpp"
#include "sim/resource_field.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"
#include "sim/world.hpp"
#include "support/run_result_equality.hpp"

namespace forage::sim {
namespace {

namespace fs = std::filesystem;

const std::string kParams = std::string(FORAGE_SOURCE_DIR) + "/params/";

AdmaSettings shipped_adma() { return std::get<AdmaSettings>(load_strategy(kParams + "adma.yaml").strategy); }

// An ADMA file over the shipped CPFA sets with `extra` lines after the thresholds.
std::string write_adma(const std::string& name, const std::string& extra) {
  const fs::path directory = fs::temp_directory_path() / "forage_adma_readings_test";
  fs::create_directories(directory);
  const fs::path path = directory / (name + ".yaml");
  std::ofstream(path) << "algorithm: adma\nuniform_strategy: " << kParams << "CPFA_u.yaml\nclustered_strategy: "
                      << kParams << "CPFA_c.yaml\n"
                      << extra;
  return path.string();
}

// The InputError's message for loading the file, or "" when it loads.
std::string load_error(const std::string& path) {
  try {
    load_strategy(path);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

Scenario busy_scenario() {
  Scenario s;
  s.robots = 12;
  s.arena_size = 8.0;
  s.resources = 400;
  s.duration = 600.0;
  return s;
}

RunResult run(const Strategy& strategy, Distribution distribution, std::uint64_t seed,
              std::vector<Decision>* decisions = nullptr) {
  World world(busy_scenario(), strategy, distribution, seed);
  world.record_decisions(decisions != nullptr);
  world.run_to_end();
  if (decisions) *decisions = world.decisions();
  return world.result();
}

TEST(AdmaReadings, TodaysReadingIsTheDefaultAndWritesNoReadingKeys) {
  const AdmaSettings today = shipped_adma();
  EXPECT_EQ(today.response, AdmaResponse::hill);
  EXPECT_EQ(today.response_exponent, 2.0);
  EXPECT_EQ(today.pickup_radius, 0.0);
  EXPECT_EQ(today.nest_window, 0.0);
  EXPECT_FALSE(today.nest_returns_to_uniform);
  EXPECT_EQ(adma_reading_yaml(today), "");
  // Spelling today's reading out loads the same settings and runs the same swarm, bit for bit.
  const auto spelled = write_adma("spelled", "pickup_threshold: 1\nnest_threshold: 1\nresponse: hill\n"
                                             "response_exponent: 2\npickup_region: survey\nnest_stimulus: active\n"
                                             "nest_returns_to_uniform: false\n");
  const auto settings = std::get<AdmaSettings>(load_strategy(spelled).strategy);
  test_support::expect_same_result(run(Strategy{today}, Distribution::powerlaw, 4),
                                   run(Strategy{settings}, Distribution::powerlaw, 4));
}

TEST(AdmaReadings, EveryReadingRoundTripsThroughItsFile) {
  AdmaSettings gate = shipped_adma();
  gate.response = AdmaResponse::gate;
  gate.pickup_threshold = 0.8;
  gate.nest_threshold = 0.25;
  gate.pickup_count = 2;
  gate.nest_count = 5;
  gate.pickup_radius = 0.6;
  gate.nest_window = 120;
  gate.nest_returns_to_uniform = true;
  AdmaSettings steep = shipped_adma();
  steep.response_exponent = 4.5;
  for (const auto& written : {gate, steep}) {
    const fs::path path = fs::path(write_adma("roundtrip", "")).parent_path() / "roundtrip.yaml";
    std::ofstream(path) << adma_strategy_to_yaml("roundtrip", kParams + "CPFA_u.yaml", kParams + "CPFA_c.yaml",
                                                 written);
    const auto read = std::get<AdmaSettings>(load_strategy(path.string()).strategy);
    EXPECT_EQ(read.response, written.response);
    EXPECT_EQ(read.response_exponent, written.response_exponent);
    EXPECT_EQ(read.pickup_threshold, written.pickup_threshold);
    EXPECT_EQ(read.nest_threshold, written.nest_threshold);
    EXPECT_EQ(read.pickup_count, written.pickup_count);
    EXPECT_EQ(read.nest_count, written.nest_count);
    EXPECT_EQ(read.pickup_radius, written.pickup_radius);
    EXPECT_EQ(read.nest_window, written.nest_window);
    EXPECT_EQ(read.nest_returns_to_uniform, written.nest_returns_to_uniform);
  }
}

TEST(AdmaReadings, BadCombinationsAreRefusedAtTheirLine) {
  struct Case {
    const char* extra;
    int line;  // of the offending key: the file's first three lines are algorithm and the two CPFA files
    const char* says;
  };
  const Case cases[] = {
      {"response: gate\npickup_threshold: 2\n", 5, "[0, 1]"},
      {"response: gate\nresponse_exponent: 3\n", 5, "only read with response: hill"},
      {"pickup_count: 3\n", 4, "only read with response: gate"},
      {"nest_count: 3\n", 4, "only read with response: gate"},
      {"pickup_radius: 0.5\n", 4, "only read with pickup_region: radius"},
      {"pickup_region: radius\n", 4, "needs 'pickup_radius'"},
      {"nest_window: 30\n", 4, "only read with nest_stimulus: recent"},
      {"nest_stimulus: recent\n", 4, "needs 'nest_window'"},
      {"response: steep\n", 4, "response"},
      {"response_exponent: 0\n", 4, "response_exponent"},
      {"pickup_region: radius\npickup_radius: 50\n", 5, "pickup_radius"},
  };
  for (const auto& c : cases) {
    const auto path = write_adma("bad", c.extra);
    const std::string error = load_error(path);
    EXPECT_NE(error.find(path + ":" + std::to_string(c.line)), std::string::npos) << c.extra << " -> " << error;
    EXPECT_NE(error.find(c.says), std::string::npos) << c.extra << " -> " << error;
  }
}

TEST(AdmaReadings, ResponseFunctions) {
  for (const double s : {0.0, 1.0, 3.0, 7.0})
    for (const double theta : {0.0, 0.5, 2.0})
      EXPECT_EQ(reading_probability(AdmaResponse::hill, 2.0, s, theta, 0.0), response_probability(s, theta));
  EXPECT_DOUBLE_EQ(reading_probability(AdmaResponse::hill, 4.0, 2.0, 1.0, 0.0), 16.0 / 17.0);
  EXPECT_DOUBLE_EQ(reading_probability(AdmaResponse::hill, 1.0, 3.0, 1.0, 0.0), 0.75);
  EXPECT_DOUBLE_EQ(reading_probability(AdmaResponse::hill, 8.0, 1.0, 1.0, 0.0), 0.5);  // every n: P(theta) = 1/2
  EXPECT_EQ(reading_probability(AdmaResponse::hill, 3.0, 0.0, 0.0, 0.0), 0.0);
  EXPECT_EQ(reading_probability(AdmaResponse::hill, 2.0, 5.0, std::numeric_limits<double>::infinity(), 0.0), 0.0);
  EXPECT_EQ(reading_probability(AdmaResponse::gate, 2.0, 3.0, 0.4, 2.0), 0.4);
  EXPECT_EQ(reading_probability(AdmaResponse::gate, 2.0, 2.0, 0.4, 2.0), 0.0);  // "above" the count, strictly
  EXPECT_EQ(reading_probability(AdmaResponse::gate, 2.0, 1.0, 0.9, 0.0), 0.9);
}

// A radius wider than the field's cells counts what a look at every resource counts.
TEST(AdmaReadings, ResourceCountsReachBeyondTheCells) {
  ResourceField field;
  field.configure(4.0, 0.3, 600);
  Random random(17);
  std::vector<std::pair<double, double>> placed;
  for (int i = 0; i < 600; ++i) {
    const double x = random.uniform(-3.9, 3.9), y = random.uniform(-3.9, 3.9);
    field.add(x, y);
    placed.emplace_back(x, y);
  }
  for (const double radius : {0.2, 0.3, 0.75, 1.6, 5.0}) {
    for (int probe = 0; probe < 20; ++probe) {
      const double x = random.uniform(-4, 4), y = random.uniform(-4, 4);
      int expected = 0;
      for (const auto& [px, py] : placed) expected += (px - x) * (px - x) + (py - y) * (py - y) <= radius * radius;
      EXPECT_EQ(field.count_within(x, y, radius), expected) << "radius " << radius;
    }
  }
}

// For each stimulus value with enough draws, the observed CPFA_c share is within
// 4 binomial standard errors of `probability(stimulus)`; returns how many values were checked.
template <typename Probability>
int expect_shares(const std::map<int, std::pair<int, int>>& draws_and_clustered, Probability probability) {
  int checked = 0;
  for (const auto& [stimulus, tally] : draws_and_clustered) {
    const auto [draws, clustered] = tally;
    if (draws < 40) continue;
    const double p = probability(stimulus);
    const double observed = double(clustered) / draws;
    if (p == 0.0 || p == 1.0)
      EXPECT_EQ(observed, p) << "stimulus " << stimulus;
    else
      EXPECT_NEAR(observed, p, 4 * std::sqrt(p * (1 - p) / draws)) << "stimulus " << stimulus;
    ++checked;
  }
  return checked;
}

std::map<int, std::pair<int, int>> pickup_tallies(const AdmaSettings& settings) {
  std::map<int, std::pair<int, int>> tallies;
  for (const auto distribution : {Distribution::powerlaw, Distribution::clustered, Distribution::uniform})
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      std::vector<Decision> decisions;
      run(Strategy{settings}, distribution, seed, &decisions);
      for (const auto& d : decisions)
        if (d.point == DecisionPoint::pickup) {
          ++tallies[static_cast<int>(d.stimulus)].first;
          tallies[static_cast<int>(d.stimulus)].second += d.choice == StrategyChoice::clustered;
        }
    }
  return tallies;
}

TEST(AdmaReadings, GateAndSteepHillDecidePickupsByTheirFormulas) {
  AdmaSettings gate = shipped_adma();
  gate.response = AdmaResponse::gate;
  gate.pickup_threshold = 0.7;
  gate.pickup_count = 2;
  EXPECT_GE(expect_shares(pickup_tallies(gate), [](int s) { return s > 2 ? 0.7 : 0.0; }), 4);
  AdmaSettings steep = shipped_adma();
  steep.response_exponent = 5;
  steep.pickup_threshold = 3;
  EXPECT_GE(expect_shares(pickup_tallies(steep),
                          [](int s) { return reading_probability(AdmaResponse::hill, 5, s, 3, 0); }),
            4);
}

TEST(AdmaReadings, PickupRadiusSetsDecisionPointOnesRegion) {
  // The survey's own reach as a radius is today's reading, bit for bit.
  AdmaSettings same = shipped_adma();
  same.pickup_radius = Scenario{}.survey_radius;
  test_support::expect_same_result(run(Strategy{shipped_adma()}, Distribution::clustered, 2),
                                   run(Strategy{same}, Distribution::clustered, 2));
  // A wide region counts far more of a cluster than the survey can (at most
  // what fits in the survey disc at the field's spacing).
  AdmaSettings wide = shipped_adma();
  wide.pickup_radius = 1.5;
  double survey_max = 0, wide_max = 0;
  for (const auto& [settings, maximum] : {std::pair{shipped_adma(), &survey_max}, std::pair{wide, &wide_max}}) {
    std::vector<Decision> decisions;
    run(Strategy{settings}, Distribution::clustered, 2, &decisions);
    for (const auto& d : decisions)
      if (d.point == DecisionPoint::pickup) *maximum = std::max(*maximum, d.stimulus);
  }
  EXPECT_GT(wide_max, 3 * survey_max);
}

TEST(AdmaReadings, NestWindowCountsOnlyRecentTrails) {
  AdmaSettings forever = shipped_adma();
  forever.nest_window = 1.0e6;  // longer than the run: every active trail
  test_support::expect_same_result(run(Strategy{shipped_adma()}, Distribution::clustered, 3),
                                   run(Strategy{forever}, Distribution::clustered, 3));
  // In one second at most a few robots lay a trail; active trails pile up far
  // beyond. A swarm that takes CPFA_c at its first pickup with a neighbour
  // lays many trails, and the record of every nest visit gives both counts.
  AdmaSettings second = shipped_adma();
  second.pickup_threshold = second.nest_threshold = 0.0;
  second.nest_window = 1.0;
  AdmaSettings active = second;
  active.nest_window = 0.0;
  double recent_max = 0, active_max = 0;
  for (const auto& [settings, maximum] : {std::pair{second, &recent_max}, std::pair{active, &active_max}}) {
    std::vector<Decision> decisions;
    run(Strategy{settings}, Distribution::clustered, 3, &decisions);
    for (const auto& d : decisions)
      if (d.point == DecisionPoint::nest) *maximum = std::max(*maximum, d.stimulus);
  }
  EXPECT_LE(recent_max, busy_scenario().robots);
  EXPECT_GT(active_max, 3 * recent_max) << "recent " << recent_max << " active " << active_max;
}

// With nest_returns_to_uniform a robot on CPFA_c draws at the nest too and its
// "no" path is CPFA_u; without it, it keeps CPFA_c (tests/adma_test.cpp).
TEST(AdmaReadings, NestCanReturnARobotToCpfaU) {
  AdmaSettings settings = shipped_adma();
  settings.nest_returns_to_uniform = true;
  settings.pickup_threshold = 0.0;  // CPFA_c at every pickup with a neighbour: many robots on CPFA_c at the nest
  settings.nest_threshold = 2;
  std::map<int, std::pair<int, int>> from_clustered;
  for (const auto distribution : {Distribution::powerlaw, Distribution::clustered})
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      std::vector<Decision> decisions;
      run(Strategy{settings}, distribution, seed, &decisions);
      std::map<int, StrategyChoice> held;
      for (const auto& d : decisions) {
        const auto before = held.count(d.robot) ? held[d.robot] : StrategyChoice::uniform;
        if (d.point == DecisionPoint::nest && before == StrategyChoice::clustered) {
          ++from_clustered[static_cast<int>(d.stimulus)].first;
          from_clustered[static_cast<int>(d.stimulus)].second += d.choice == StrategyChoice::clustered;
        }
        held[d.robot] = d.choice;
      }
    }
  int returned = 0;
  for (const auto& [stimulus, tally] : from_clustered) returned += tally.first - tally.second;
  EXPECT_GT(returned, 50);
  // Robots leaving CPFA_c at the nest lay few trails, so most of these draws see none (P = 0).
  EXPECT_GE(expect_shares(from_clustered, [](int s) { return response_probability(s, 2); }), 1);
}

// ---------------------------------------------------------------------------
// The composition check

struct Sample {
  double mean = 0, variance = 0;
  int clustered_choices = 0;
};

Sample delivered_over(const Strategy& strategy, Distribution distribution, int runs) {
  Sample sample;
  std::vector<double> values;
  for (int r = 0; r < runs; ++r) {
    const auto result = run(strategy, distribution, derive_seed(30, static_cast<std::uint64_t>(r)));
    values.push_back(result.resources_delivered);
    sample.clustered_choices += result.clustered_strategy_choices;
  }
  for (const double v : values) sample.mean += v / runs;
  for (const double v : values) sample.variance += (v - sample.mean) * (v - sample.mean) / (runs - 1);
  return sample;
}

// |difference of means| in standard errors of the difference.
double separation(const Sample& a, const Sample& b, int runs) {
  const double error = std::sqrt((a.variance + b.variance) / runs);
  return error > 0 ? std::abs(a.mean - b.mean) / error : (a.mean == b.mean ? 0.0 : 1e9);
}

// Every reading, with thresholds that can never give CPFA_c.
std::vector<std::pair<std::string, AdmaSettings>> never_clustered_readings() {
  const double never = std::numeric_limits<double>::infinity();
  std::vector<std::pair<std::string, AdmaSettings>> readings;
  AdmaSettings today = shipped_adma();
  today.pickup_threshold = today.nest_threshold = never;
  readings.emplace_back("today", today);
  AdmaSettings steep = today;
  steep.response_exponent = 6;
  readings.emplace_back("steep hill", steep);
  AdmaSettings gate = shipped_adma();
  gate.response = AdmaResponse::gate;
  gate.pickup_threshold = gate.nest_threshold = 0.0;
  readings.emplace_back("gate", gate);
  AdmaSettings wide = today;
  wide.pickup_radius = 1.0;
  readings.emplace_back("radius", wide);
  AdmaSettings recent = today;
  recent.nest_window = 60;
  recent.nest_returns_to_uniform = true;
  readings.emplace_back("recent trails, may return", recent);
  return readings;
}

const Distribution kAllFive[] = {Distribution::uniform, Distribution::clustered, Distribution::powerlaw,
                                 Distribution::jumble, Distribution::mystery};

TEST(AdmaComposition, NeverClusteredAdmaIsItsCpfaUForEveryReading) {
  constexpr int kRuns = 12;
  const AdmaSettings adma = shipped_adma();
  for (const auto distribution : kAllFive) {
    const Sample cpfa_u = delivered_over(Strategy{adma.uniform_strategy}, distribution, kRuns);
    for (const auto& [name, reading] : never_clustered_readings()) {
      const Sample composed = delivered_over(Strategy{reading}, distribution, kRuns);
      SCOPED_TRACE(name + " on " + distribution_name(distribution));
      EXPECT_EQ(composed.clustered_choices, 0);
      // 3.5 standard errors: a fixed-seed check that is not on the edge of chance.
      EXPECT_LT(separation(composed, cpfa_u, kRuns), 3.5)
          << "ADMA " << composed.mean << " vs CPFA_u " << cpfa_u.mean;
    }
  }
}

// The check can fail: an ADMA that does choose its CPFA_c, here one that
// gives up at every search step, is told apart from CPFA_u by the same measure.
TEST(AdmaComposition, TheCheckTellsAChoosingAdmaFromCpfaU) {
  constexpr int kRuns = 12;
  AdmaSettings eager = shipped_adma();
  eager.pickup_threshold = eager.nest_threshold = 0.0;  // CPFA_c at the first pickup with a neighbour
  eager.clustered_strategy.probability_of_returning_to_nest = 1.0;
  const Sample cpfa_u = delivered_over(Strategy{eager.uniform_strategy}, Distribution::clustered, kRuns);
  const Sample choosing = delivered_over(Strategy{eager}, Distribution::clustered, kRuns);
  EXPECT_GT(choosing.clustered_choices, 0);
  EXPECT_GT(separation(choosing, cpfa_u, kRuns), 3.5) << choosing.mean << " vs " << cpfa_u.mean;
}

}  // namespace
}  // namespace forage::sim
