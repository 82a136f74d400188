#include "sim/robot_index.hpp"

#include <algorithm>

namespace forage::sim {

void RobotIndex::configure(int robots, double cell_size) {
  inverse_cell_size_ = 1.0 / cell_size;
  std::uint32_t buckets = 16;
  while (buckets < 2u * static_cast<std::uint32_t>(robots)) buckets *= 2;
  mask_ = buckets - 1;
  bucket_start_.assign(buckets + 1, 0);
  bucket_of_.assign(static_cast<std::size_t>(robots), 0);
  order_.assign(static_cast<std::size_t>(robots), 0);
}

void RobotIndex::rebuild(const double* x, const double* y, int robots) {
  std::fill(bucket_start_.begin(), bucket_start_.end(), 0u);
  for (int i = 0; i < robots; ++i) {
    const std::uint32_t bucket = hash(cell(x[i]), cell(y[i]));
    bucket_of_[static_cast<std::size_t>(i)] = bucket;
    ++bucket_start_[bucket + 1];
  }
  for (std::size_t b = 1; b < bucket_start_.size(); ++b) bucket_start_[b] += bucket_start_[b - 1];
  // Counting sort; a second pass with moving cursors keeps robots in index order per bucket.
  for (int i = 0; i < robots; ++i) {
    const std::uint32_t bucket = bucket_of_[static_cast<std::size_t>(i)];
    order_[bucket_start_[bucket]++] = i;
  }
  for (std::size_t b = bucket_start_.size() - 1; b > 0; --b) bucket_start_[b] = bucket_start_[b - 1];
  bucket_start_[0] = 0;
}

}  // namespace forage::sim
