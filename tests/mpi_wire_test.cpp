// The MPI back-end's message format: round trips of everything a batch and a
// result carry. No MPI needed, so these run in every build.
#include <gtest/gtest.h>

#include <cstring>

#include "evaluators/mpi_wire.hpp"
#include "sim/scenario.hpp"
#include "sim/trial.hpp"

namespace forage::evaluators {
namespace {

sim::CpfaParameters some_cpfa(double base) {
  sim::CpfaParameters p;
  p.probability_of_switching_to_search = base + 0.1;
  p.probability_of_returning_to_nest = base + 0.2;
  p.uninformed_search_variation = base + 0.3;
  p.rate_of_informed_search_decay = base + 0.4;
  p.rate_of_site_fidelity = base + 0.5;
  p.rate_of_laying_pheromone = base + 0.6;
  p.rate_of_pheromone_decay = 1.0 / (3.0 + base);  // not exactly representable in decimal
  return p;
}

bool same_cpfa(const sim::CpfaParameters& a, const sim::CpfaParameters& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(MpiWire, StrategiesRoundTrip) {
  sim::AdmaSettings adma;
  adma.uniform_strategy = some_cpfa(1.0);
  adma.clustered_strategy = some_cpfa(2.0);
  adma.uniform_strategy_file = "CPFA_u.yaml";
  adma.clustered_strategy_file = "";
  adma.pickup_threshold = 3.25;
  adma.nest_threshold = 1.0 / 7.0;
  adma.response = sim::AdmaResponse::gate;  // every reading setting away from its default
  adma.response_exponent = 3.5;
  adma.pickup_count = 2.5;
  adma.nest_count = 11;
  adma.pickup_radius = 0.75;
  adma.nest_window = 90;
  adma.nest_returns_to_uniform = true;
  const std::vector<sim::Strategy> strategies = {some_cpfa(0.0), adma, sim::DdsaSettings{}};

  wire::Writer writer;
  for (const auto& strategy : strategies) wire::put_strategy(writer, strategy);
  wire::Reader reader(writer.bytes());
  const auto cpfa = wire::get_strategy(reader);
  const auto adma_back = wire::get_strategy(reader);
  const auto ddsa = wire::get_strategy(reader);
  EXPECT_TRUE(reader.at_end());

  ASSERT_TRUE(std::holds_alternative<sim::CpfaParameters>(cpfa));
  EXPECT_TRUE(same_cpfa(std::get<sim::CpfaParameters>(cpfa), some_cpfa(0.0)));
  ASSERT_TRUE(std::holds_alternative<sim::AdmaSettings>(adma_back));
  const auto& a = std::get<sim::AdmaSettings>(adma_back);
  EXPECT_TRUE(same_cpfa(a.uniform_strategy, adma.uniform_strategy));
  EXPECT_TRUE(same_cpfa(a.clustered_strategy, adma.clustered_strategy));
  EXPECT_EQ(a.uniform_strategy_file, adma.uniform_strategy_file);
  EXPECT_EQ(a.clustered_strategy_file, adma.clustered_strategy_file);
  EXPECT_EQ(a.pickup_threshold, adma.pickup_threshold);
  EXPECT_EQ(a.nest_threshold, adma.nest_threshold);
  EXPECT_EQ(a.response, adma.response);
  EXPECT_EQ(a.response_exponent, adma.response_exponent);
  EXPECT_EQ(a.pickup_count, adma.pickup_count);
  EXPECT_EQ(a.nest_count, adma.nest_count);
  EXPECT_EQ(a.pickup_radius, adma.pickup_radius);
  EXPECT_EQ(a.nest_window, adma.nest_window);
  EXPECT_EQ(a.nest_returns_to_uniform, adma.nest_returns_to_uniform);
  EXPECT_TRUE(std::holds_alternative<sim::DdsaSettings>(ddsa));
}

TEST(MpiWire, RealResultRoundTripsBitForBit) {
  sim::Scenario scenario = sim::default_scenario();
  scenario.duration = 60;
  scenario.robots = 6;
  scenario.resources = 200;
  scenario.arena_size = 10;
  for (const auto distribution : {sim::Distribution::uniform, sim::Distribution::mystery}) {
    const sim::RunResult result = sim::run_trial(scenario, some_cpfa(0.0), distribution, 42);
    wire::Writer writer;
    wire::put_result(writer, result);
    wire::Reader reader(writer.bytes());
    const sim::RunResult back = wire::get_result(reader);
    EXPECT_TRUE(reader.at_end());
    EXPECT_EQ(back.resources_delivered, result.resources_delivered);
    EXPECT_EQ(std::memcmp(&back.deliveries_per_minute, &result.deliveries_per_minute, sizeof(double)), 0);
    EXPECT_EQ(back.collisions, result.collisions);
    EXPECT_EQ(back.pheromones_laid, result.pheromones_laid);
    EXPECT_EQ(back.site_fidelity_returns, result.site_fidelity_returns);
    EXPECT_EQ(std::memcmp(&back.distance_driven, &result.distance_driven, sizeof(double)), 0);
    EXPECT_EQ(back.uniform_strategy_choices, result.uniform_strategy_choices);
    EXPECT_EQ(back.clustered_strategy_choices, result.clustered_strategy_choices);
    EXPECT_EQ(back.initially_isolated_resources, result.initially_isolated_resources);
    EXPECT_EQ(back.initial_resources, result.initial_resources);
    EXPECT_STREQ(back.placed_distribution, result.placed_distribution);
    EXPECT_NE(std::string(back.placed_distribution), "");
    EXPECT_EQ(back.delivery_hash, result.delivery_hash);
    EXPECT_EQ(back.delivered_by_minute, result.delivered_by_minute);
    EXPECT_EQ(back.delivered_by_minute.size(), 1u);  // one minute simulated
  }
}

TEST(MpiWire, PlacedDistributionNamesMapBack) {
  for (const char* name : {"", "uniform", "clustered", "powerlaw"}) {
    sim::RunResult result;
    result.placed_distribution = name;
    wire::Writer writer;
    wire::put_result(writer, result);
    wire::Reader reader(writer.bytes());
    EXPECT_STREQ(wire::get_result(reader).placed_distribution, name);
  }
}

TEST(MpiWire, BatchRoundTripSharesStrategies) {
  sim::Scenario scenario = sim::default_scenario();
  scenario.duration = 123.5;
  scenario.robots = 7;
  const sim::Strategy first = some_cpfa(0.0);
  const sim::Strategy second = sim::DdsaSettings{};
  const std::vector<TrialTask> tasks = {{&first, sim::Distribution::uniform, 11},
                                        {&second, sim::Distribution::jumble, 12},
                                        {&first, sim::Distribution::powerlaw, 0xffffffffffffffffULL}};
  const wire::Bytes bytes = wire::encode_batch(9, 3, scenario, tasks);
  const wire::Batch batch = wire::decode_batch(bytes.data(), bytes.size());
  EXPECT_EQ(batch.id, 9u);
  EXPECT_EQ(batch.threads, 3);
  EXPECT_EQ(std::memcmp(static_cast<const sim::ScenarioNumbers*>(&batch.scenario),
                        static_cast<const sim::ScenarioNumbers*>(&scenario), sizeof(sim::ScenarioNumbers)),
            0);
  EXPECT_FALSE(batch.scenario.resource_layout);
  ASSERT_EQ(batch.strategies.size(), 2u);  // `first` is sent once
  ASSERT_EQ(batch.tasks.size(), 3u);
  EXPECT_EQ(batch.tasks[0].strategy, batch.tasks[2].strategy);
  EXPECT_NE(batch.tasks[0].strategy, batch.tasks[1].strategy);
  EXPECT_EQ(batch.tasks[1].distribution, sim::Distribution::jumble);
  EXPECT_EQ(batch.tasks[2].seed, 0xffffffffffffffffULL);
  EXPECT_TRUE(std::holds_alternative<sim::DdsaSettings>(batch.strategies[batch.tasks[1].strategy]));
}

TEST(MpiWire, AResourceLayoutTravelsWithItsScenario) {
  sim::Scenario scenario = sim::default_scenario();
  auto layout = std::make_shared<sim::ResourceLayout>();
  layout->file = "/maps/field.csv";
  layout->hash = "xxh64:0123456789abcdef";
  layout->x = {1.0 / 3, -14.5, 0.1 + 0.2};
  layout->y = {2.5, 1e-300, -7.25};
  scenario.resources = 3;
  scenario.resource_layout = layout;
  wire::Writer writer;
  wire::put_scenario(writer, scenario);
  wire::Reader reader(writer.bytes());
  const sim::Scenario back = wire::get_scenario(reader);
  EXPECT_TRUE(reader.at_end());
  ASSERT_TRUE(back.resource_layout);
  EXPECT_EQ(back.resource_layout->file, layout->file);
  EXPECT_EQ(back.resource_layout->hash, layout->hash);
  EXPECT_EQ(back.resource_layout->x, layout->x);  // bit for bit
  EXPECT_EQ(back.resource_layout->y, layout->y);
  EXPECT_EQ(sim::scenario_to_yaml(back), sim::scenario_to_yaml(scenario));
  // A count that is not the scenario's is a damaged message.
  scenario.resources = 4;
  wire::Writer wrong;
  wire::put_scenario(wrong, scenario);
  wire::Reader wrong_reader(wrong.bytes());
  EXPECT_THROW(wire::get_scenario(wrong_reader), std::runtime_error);
}

TEST(MpiWire, ShortOrPaddedMessagesAreRefused) {
  sim::Scenario scenario = sim::default_scenario();
  const sim::Strategy strategy = some_cpfa(0.0);
  const std::vector<TrialTask> tasks = {{&strategy, sim::Distribution::uniform, 1}};
  wire::Bytes bytes = wire::encode_batch(1, 0, scenario, tasks);
  for (std::size_t size : {std::size_t{0}, std::size_t{5}, bytes.size() - 1})
    EXPECT_THROW(wire::decode_batch(bytes.data(), size), std::runtime_error) << size;
  bytes.push_back(0);
  EXPECT_THROW(wire::decode_batch(bytes.data(), bytes.size()), std::runtime_error);
}

}  // namespace
}  // namespace forage::evaluators
