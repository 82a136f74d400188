#pragma once
// A spatial hash of robot positions, rebuilt at the start of every tick, so a
// robot's neighbour query looks at a handful of robots whatever the swarm size.
// The table has a power-of-two size >= 2 x robots, so rebuilding costs O(robots)
// and a large arena costs nothing extra.
#include <cstdint>
#include <cmath>
#include <vector>

namespace forage::sim {

class RobotIndex {
 public:
  // `cell_size` >= the largest interaction distance plus two ticks of motion.
  void configure(int robots, double cell_size);
  void rebuild(const double* x, const double* y, int robots);

  // Calls visit(j) for every robot indexed in the cells at Chebyshev distance
  // exactly `ring` from (x, y)'s cell (ring 0: its own cell).
  template <typename Visit>
  void visit_ring(double x, double y, int ring, Visit&& visit) const {
    const std::int64_t column = cell(x);
    const std::int64_t row = cell(y);
    for (std::int64_t r = row - ring; r <= row + ring; ++r) {
      const bool edge_row = r == row - ring || r == row + ring;
      const std::int64_t step = edge_row || ring == 0 ? 1 : 2 * ring;
      for (std::int64_t c = column - ring; c <= column + ring; c += step) {
        const std::uint32_t bucket = hash(c, r);
        for (std::uint32_t k = bucket_start_[bucket]; k < bucket_start_[bucket + 1]; ++k) visit(order_[k]);
      }
    }
  }
  double cell_size() const { return 1.0 / inverse_cell_size_; }

  // Calls visit(j) for every robot indexed in the 3 x 3 cells around (x, y);
  // includes false positives from hash sharing, which callers filter by distance.
  template <typename Visit>
  void visit_near(double x, double y, Visit&& visit) const {
    const std::int64_t column = cell(x);
    const std::int64_t row = cell(y);
    for (std::int64_t r = row - 1; r <= row + 1; ++r)
      for (std::int64_t c = column - 1; c <= column + 1; ++c) {
        const std::uint32_t bucket = hash(c, r);
        for (std::uint32_t k = bucket_start_[bucket]; k < bucket_start_[bucket + 1]; ++k) visit(order_[k]);
      }
  }

 private:
  std::int64_t cell(double coordinate) const {
    return static_cast<std::int64_t>(std::floor(coordinate * inverse_cell_size_));
  }
  std::uint32_t hash(std::int64_t column, std::int64_t row) const {
    const auto mixed = static_cast<std::uint64_t>(column) * 0x9e3779b97f4a7c15ULL ^
                       static_cast<std::uint64_t>(row) * 0xc2b2ae3d27d4eb4fULL;
    return static_cast<std::uint32_t>((mixed ^ (mixed >> 29)) & mask_);
  }

  double inverse_cell_size_ = 1.0;
  std::uint32_t mask_ = 0;
  std::vector<std::uint32_t> bucket_start_;  // size buckets + 1
  std::vector<std::uint32_t> bucket_of_;     // per robot
  std::vector<int> order_;                   // robots sorted by bucket
};

}  // namespace forage::sim
