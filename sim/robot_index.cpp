#include "sim/robot_index.hpp"

#include <algorithm>

namespace forage::sim {

void RobotIndex::configure(int robots, double cell_size) {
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
  previous_[i] = -1;
  next_[i] = head_[bucket];
  if (next_[i] >= 0) previous_[static_cast<std::size_t>(next_[i])] = robot;
  head_[bucket] = robot;
}

}  // namespace forage::sim
