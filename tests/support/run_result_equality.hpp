#pragma once
// Two runs' results equal field by field, the doubles bit for bit: what the
// determinism, engine-equivalence and replay tests all assert.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>

#include "sim/trial.hpp"

namespace forage::test_support {

inline std::uint64_t bits(double value) { return std::bit_cast<std::uint64_t>(value); }

inline void expect_same_result(const sim::RunResult& a, const sim::RunResult& b) {
  EXPECT_EQ(a.resources_delivered, b.resources_delivered);
  EXPECT_EQ(bits(a.deliveries_per_minute), bits(b.deliveries_per_minute));
  EXPECT_EQ(a.collisions, b.collisions);
  EXPECT_EQ(a.pheromones_laid, b.pheromones_laid);
  EXPECT_EQ(a.site_fidelity_returns, b.site_fidelity_returns);
  EXPECT_EQ(bits(a.distance_driven), bits(b.distance_driven));
  EXPECT_EQ(a.uniform_strategy_choices, b.uniform_strategy_choices);
  EXPECT_EQ(a.clustered_strategy_choices, b.clustered_strategy_choices);
  EXPECT_EQ(a.initially_isolated_resources, b.initially_isolated_resources);
  EXPECT_EQ(a.initial_resources, b.initial_resources);
  EXPECT_STREQ(a.placed_distribution, b.placed_distribution);
  EXPECT_EQ(a.delivery_hash, b.delivery_hash);
  EXPECT_EQ(a.delivered_by_minute, b.delivered_by_minute);
}

}  // namespace forage::test_support
