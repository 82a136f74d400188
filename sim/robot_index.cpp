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
