#include "sim/robot_index.hpp"

#include <algorithm>

namespace forage::sim {

void RobotIndex::configure(int robots, double cell_size, bool with_cells) {
  cell_size_ = cell_size;
  inverse_cell_size_ = 1.0 / cell_size;
  // A sparse table (>= 16 buckets a robot) keeps unrelated robots that share
  // a bucket rare: each is a wasted candidate in every scan of that bucket.
  std::uint32_t buckets = 256;
  while (buckets < 16u * static_cast<std::uint32_t>(robots)) buckets *= 2;
  mask_ = buckets - 1;
  head_.assign(buckets, -1);
  next_.assign(static_cast<std::size_t>(robots), -1);
  previous_.assign(static_cast<std::size_t>(robots), -1);
  bucket_of_.assign(static_cast<std::size_t>(robots), buckets);  // "in no bucket"
  column_of_.assign(static_cast<std::size_t>(robots), INT64_MIN);
  row_of_.assign(static_cast<std::size_t>(robots), INT64_MIN);
  const std::size_t cell_robots = with_cells ? static_cast<std::size_t>(robots) : 0;
  cell_runs_.assign(with_cells ? buckets : 0, CellRun{});
  cell_robot_.assign(cell_robots, 0);
  cell_slot_.assign(cell_robots, 0);
  cell_bucket_of_.assign(cell_robots, 0);
  cell_x_.assign(cell_robots, 0.0);
  cell_y_.assign(cell_robots, 0.0);
  cells_unsorted_ = with_cells;
  by_cell_.resize(cell_robots);
  for (std::size_t i = 0; i < by_cell_.size(); ++i) by_cell_[i] = static_cast<int>(i);
  sorted_key_.assign(cell_robots, 0);
  sorted_x_.assign(cell_robots, 0.0);
  sorted_y_.assign(cell_robots, 0.0);
  pairs_.clear();
  pairs_.reserve(4 * cell_robots);
}

void RobotIndex::insert_all(const double* x, const double* y, int robots) {
  for (int i = 0; i < robots; ++i) update(i, x[i], y[i]);
}

void RobotIndex::move(int robot, std::uint32_t bucket) {
  const auto i = static_cast<std::size_t>(robot);
  if (bucket_of_[i] <= mask_) {
    if (previous_[i] >= 0)
      next_[static_cast<std::size_t>(previous_[i])] = next_[i];
    else
      head_[bucket_of_[i]] = next_[i];
    if (next_[i] >= 0) previous_[static_cast<std::size_t>(next_[i])] = previous_[i];
  }
  bucket_of_[i] = bucket;
  cells_unsorted_ = !cell_slot_.empty();
  previous_[i] = -1;
  next_[i] = head_[bucket];
  if (next_[i] >= 0) previous_[static_cast<std::size_t>(next_[i])] = robot;
  head_[bucket] = robot;
}

// A counting sort of the robots by bucket that touches only the occupied buckets (the table has 16 or more
// buckets a robot): the runs are laid out in the order their buckets first occur in robot order.
void RobotIndex::sort_cells_now(const double* x, const double* y) {
  for (const std::uint32_t bucket : cell_bucket_of_) cell_runs_[bucket].count = 0;  // the last sort's runs
  for (const std::uint32_t bucket : bucket_of_) ++cell_runs_[bucket].count;
  // A run gets its place where its bucket first occurs (its count turned negative: placed), then its
  // begin serves as the cursor its robots are written at.
  int next = 0;
  for (std::size_t i = 0; i < bucket_of_.size(); ++i) {
    CellRun& run = cell_runs_[bucket_of_[i]];
    if (run.count > 0) run.begin = next, next += run.count, run.count = -run.count;
    const auto slot = static_cast<std::size_t>(run.begin++);
    cell_robot_[slot] = static_cast<int>(i);
    cell_x_[slot] = x[i], cell_y_[slot] = y[i];
    cell_slot_[i] = static_cast<int>(slot);
    cell_bucket_of_[i] = bucket_of_[i];
  }
  for (const std::uint32_t bucket : bucket_of_) {
    CellRun& run = cell_runs_[bucket];
    if (run.count < 0) run.count = -run.count, run.begin -= run.count;
  }
  cells_unsorted_ = false;
}

}  // namespace forage::sim

namespace forage::sim {

// Insertion sort of the last order by the robots' keys now: robots change cell seldom, so it is nearly
// sorted already; a sort from scratch if it is not (the first search, robots thrown far).
void RobotIndex::sort_by_cell() {
  const std::size_t n = by_cell_.size();
  for (std::size_t p = 0; p < n; ++p) sorted_key_[p] = cell_key(static_cast<std::size_t>(by_cell_[p]));
  std::size_t moves = 0;
  for (std::size_t p = 1; p < n && moves <= 8 * n; ++p) {
    const std::uint64_t key = sorted_key_[p];
    const int robot = by_cell_[p];
    std::size_t q = p;
    for (; q > 0 && sorted_key_[q - 1] > key; --q) sorted_key_[q] = sorted_key_[q - 1], by_cell_[q] = by_cell_[q - 1];
    sorted_key_[q] = key, by_cell_[q] = robot;
    moves += p - q;
  }
  if (moves <= 8 * n) return;
  std::sort(by_cell_.begin(), by_cell_.end(), [&](int a, int b) {
    const std::uint64_t key_a = cell_key(static_cast<std::size_t>(a)), key_b = cell_key(static_cast<std::size_t>(b));
    return key_a != key_b ? key_a < key_b : a < b;
  });
  for (std::size_t p = 0; p < n; ++p) sorted_key_[p] = cell_key(static_cast<std::size_t>(by_cell_[p]));
}

// A robot's partners within reach are in its 3 x 3 cells (the reach is below the cell size); each pair is
// tested from the robot first in key order: the rest of its own cell and the next cell of its row (one
// run, keys k .. k + 1), and the three cells of the next row (keys k + 2^32 - 1 .. k + 2^32 + 1, one
// run). The runs' ends only move forward as the keys grow.
const std::vector<std::array<int, 2>>& RobotIndex::pairs_within(const double* x, const double* y,
                                                                double reach_squared) {
  sort_by_cell();
  const std::size_t n = by_cell_.size();
  for (std::size_t p = 0; p < n; ++p) {
    const auto robot = static_cast<std::size_t>(by_cell_[p]);
    sorted_x_[p] = x[robot], sorted_y_[p] = y[robot];
  }
  constexpr std::uint64_t kNextRow = std::uint64_t{1} << 32;
  pairs_.resize(std::max<std::size_t>(pairs_.size(), 4 * n + 64));
  std::size_t found = 0, row_end = 0, next_begin = 0, next_end = 0;
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint64_t key = sorted_key_[p];
    while (row_end < n && sorted_key_[row_end] <= key + 1) ++row_end;
    while (next_begin < n && sorted_key_[next_begin] < key + kNextRow - 1) ++next_begin;
    next_end = std::max(next_end, next_begin);
    while (next_end < n && sorted_key_[next_end] <= key + kNextRow + 1) ++next_end;
    // Room for every candidate, so a pair is written without a branch and kept by advancing the count.
    const std::size_t candidates = (row_end - p - 1) + (next_end - next_begin);
    if (pairs_.size() < found + candidates + 1) pairs_.resize(2 * (found + candidates + 1));
    const double px = sorted_x_[p], py = sorted_y_[p];
    const int robot = by_cell_[p];
    const auto test = [&](std::size_t q) {
      const double dx = sorted_x_[q] - px, dy = sorted_y_[q] - py;
      pairs_[found] = {robot, by_cell_[q]};
      found += static_cast<std::size_t>(dx * dx + dy * dy < reach_squared);
    };
    for (std::size_t q = p + 1; q < row_end; ++q) test(q);
    for (std::size_t q = next_begin; q < next_end; ++q) test(q);
  }
  pairs_.resize(found);
  return pairs_;
}

}  // namespace forage::sim
