// The robot index's cell list (sim/robot_index.hpp) visits what its hash
// visits: the same robots, false positives and repeats included, at the
// positions last given, while robots move within cells, across them and
// far away, and whether or not the list was sorted since the last move that
// stayed in a bucket. Its pair search finds every pair within a reach, each
// once, as a search over all pairs does, and it tells where the hash visits
// robots twice.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <tuple>
#include <vector>

#include "sim/robot_index.hpp"

namespace forage::sim {
namespace {

using Visit = std::tuple<int, double, double>;

std::vector<Visit> hash_visits(const RobotIndex& index, const std::vector<double>& x, const std::vector<double>& y,
                               double at_x, double at_y) {
  std::vector<Visit> visits;
  index.visit_near(at_x, at_y, [&](int robot) {
    visits.emplace_back(robot, x[static_cast<std::size_t>(robot)], y[static_cast<std::size_t>(robot)]);
  });
  std::sort(visits.begin(), visits.end());
  return visits;
}

std::vector<Visit> cell_visits(const RobotIndex& index, double at_x, double at_y) {
  std::vector<Visit> visits;
  index.visit_cells_near(at_x, at_y, [&](int robot, double x, double y) { visits.emplace_back(robot, x, y); });
  std::sort(visits.begin(), visits.end());
  return visits;
}

// Robots from `first` on nudged (within their cell or into the next), about one in `far` thrown anywhere
// in `side` metres; the index told of every move.
void move_robots(std::mt19937_64& random, RobotIndex& index, std::vector<double>& x, std::vector<double>& y,
                 std::size_t first, double side, double nudge_size, unsigned far) {
  std::uniform_real_distribution<double> anywhere(-side / 2, side / 2), nudge(-nudge_size, nudge_size);
  for (std::size_t i = first; i < x.size(); ++i) {
    if (random() % far == 0) {
      x[i] = anywhere(random), y[i] = anywhere(random);
    } else {
      x[i] += nudge(random), y[i] += nudge(random);
    }
    index.update(static_cast<int>(i), x[i], y[i]);
  }
}

// Robots spread over `side` metres in cells of one metre: with many cells a bucket, the hash's buckets hold
// robots from far away (false positives the cell list must repeat).
void expect_cells_follow_the_hash(int robots, double side, std::uint32_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> anywhere(-side / 2, side / 2);
  RobotIndex index;
  index.configure(robots, 1.0, /*with_cells=*/true);
  std::vector<double> x(static_cast<std::size_t>(robots)), y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = anywhere(random), y[i] = anywhere(random);
  index.insert_all(x.data(), y.data(), robots);
  int false_positives = 0, compared = 0;
  for (int round = 0; round < 200; ++round) {
    move_robots(random, index, x, y, 0, side, 0.2, 50);
    // Every other round the list is sorted only now and then: positions must follow the updates anyway
    // while no robot changes bucket, and a sort must catch up with those that did.
    if (round % 2 != 0 && random() % 3 != 0) continue;
    index.sort_cells(x.data(), y.data());
    for (int query = 0; query < 20; ++query) {
      const std::size_t robot = random() % x.size();
      const auto expected = hash_visits(index, x, y, x[robot], y[robot]);
      EXPECT_EQ(cell_visits(index, x[robot], y[robot]), expected) << "round " << round << " robot " << robot;
      for (const auto& [other, ox, oy] : expected)
        false_positives += std::max(std::abs(ox - x[robot]), std::abs(oy - y[robot])) > 2.0;
      ++compared;
    }
  }
  EXPECT_GT(compared, 2000);
  // The comparison covered what makes it hard: robots of other cells sharing a bucket.
  if (side > 100) {
    EXPECT_GT(false_positives, 0);
  }
}

TEST(RobotIndexCells, VisitWhatTheHashVisitsInACrowd) { expect_cells_follow_the_hash(240, 12.0, 1); }

TEST(RobotIndexCells, VisitWhatTheHashVisitsWhereBucketsAreShared) { expect_cells_follow_the_hash(300, 400.0, 2); }

TEST(RobotIndexCells, PositionsFollowUpdatesWithinABucket) {
  RobotIndex index;
  index.configure(3, 1.0, /*with_cells=*/true);
  std::vector<double> x = {0.5, 0.6, 5.5}, y = {0.5, 0.4, 5.5};
  index.insert_all(x.data(), y.data(), 3);
  index.sort_cells(x.data(), y.data());
  index.update(1, 0.7, 0.45);  // the same cell: no sort needed
  x[1] = 0.7, y[1] = 0.45;
  EXPECT_EQ(cell_visits(index, 0.5, 0.5), hash_visits(index, x, y, 0.5, 0.5));
  EXPECT_EQ(cell_visits(index, 0.5, 0.5).size(), 2u);
}

// Every pair {i < j} whose squared distance, rounded as the look computes it, is below reach_squared.
std::vector<std::array<int, 2>> all_pairs_within(const std::vector<double>& x, const std::vector<double>& y,
                                                 double reach_squared) {
  std::vector<std::array<int, 2>> pairs;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j)
      if ((x[j] - x[i]) * (x[j] - x[i]) + (y[j] - y[i]) * (y[j] - y[i]) < reach_squared)
        pairs.push_back({static_cast<int>(i), static_cast<int>(j)});
  return pairs;
}

std::vector<std::array<int, 2>> ordered(std::vector<std::array<int, 2>> pairs) {
  for (auto& pair : pairs)
    if (pair[0] > pair[1]) std::swap(pair[0], pair[1]);
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// Robots crowded in a few metres (many pairs, several a cell, pairs at exactly the reach's distance along
// a row and a column) or spread wide (hash buckets shared by far cells), moved between searches.
void expect_pairs_of_a_search_over_all_pairs(int robots, double side, std::uint32_t seed, std::size_t least_pairs) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> anywhere(-side / 2, side / 2);
  constexpr double kCell = 0.3, kReach = 0.27;
  RobotIndex index;
  index.configure(robots, kCell, /*with_cells=*/true);
  std::vector<double> x(static_cast<std::size_t>(robots)), y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = anywhere(random), y[i] = anywhere(random);
  // Pairs exactly at the reach, and two robots at one place.
  x[1] = x[0] + kReach, y[1] = y[0];
  x[2] = x[0], y[2] = y[0] + kReach;
  x[3] = x[4], y[3] = y[4];
  index.insert_all(x.data(), y.data(), robots);
  std::size_t pairs = 0;
  for (int round = 0; round < 50; ++round) {
    const auto expected = all_pairs_within(x, y, kReach * kReach);
    EXPECT_EQ(ordered(index.pairs_within(x.data(), y.data(), kReach * kReach)), expected) << "round " << round;
    pairs += expected.size();
    move_robots(random, index, x, y, 5, side, 0.1, 40);  // the first five keep their exact distances
  }
  EXPECT_GT(pairs, least_pairs);
}

TEST(RobotIndexPairs, FindEveryPairWithinReachOnceInACrowd) { expect_pairs_of_a_search_over_all_pairs(240, 5.0, 3, 10000); }

TEST(RobotIndexPairs, FindEveryPairWithinReachOnceInAWideArena) {
  expect_pairs_of_a_search_over_all_pairs(400, 60.0, 4, 100);
}

}  // namespace
}  // namespace forage::sim
