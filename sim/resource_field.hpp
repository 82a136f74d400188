#pragma once
// The resources lying in the arena, in a uniform grid so that finding the one
// in reach or counting those around a pickup costs the same for 1,280 or
// 128,000 resources. Resources are referred to by index; a picked-up one is
// unlinked from its cell. Memory is sized once (configure) and reused.
//
// Up to kDirectCells cells the grid is dense (one list head per cell, the
// fastest look-up). Beyond, it is sparse: cells are hashed into a table sized
// by the number of resources, not by the arena's area, so a 10 km arena with
// 1,280 resources costs what a 30 m one does (a dense grid would take 5 GB).
// Each resource remembers its cell, and a visit of a cell skips the other
// cells that share its bucket, so queries see exactly the resources a dense
// grid would give them.
#include <cstdint>
#include <vector>

namespace forage::sim {

class ResourceField {
 public:
  // `half_size`: half the arena side (metres); `cell_size` >= every query radius
  // but count_within's.
  void configure(double half_size, double cell_size, int capacity);
  void clear();

  int add(double x, double y);
  void remove(int index);
  bool present(int index) const { return present_[static_cast<std::size_t>(index)] != 0; }

  // The lowest-index present resource within `radius` of (x, y), or -1. With
  // `nearest`, also the distance of the nearest present resource in the
  // surrounding cells when it is closer than *nearest.
  int find_within(double x, double y, double radius, double* nearest = nullptr) const;
  // Present resources within `radius` of (x, y), not counting `excluded` (any
  // radius: one wider than a cell looks at more cells).
  int count_within(double x, double y, double radius, int excluded = -1) const;

  int remaining() const { return remaining_; }
  int placed() const { return static_cast<int>(x_.size()); }
  double x(int index) const { return x_[static_cast<std::size_t>(index)]; }
  double y(int index) const { return y_[static_cast<std::size_t>(index)]; }

  // A dense grid up to this many cells (16 MB of list heads).
  static constexpr std::int64_t kDirectCells = std::int64_t{1} << 22;
  // Bytes configure(half_size, cell_size, capacity) allocates (for the memory estimate).
  static std::int64_t bytes_for(double half_size, double cell_size, int capacity);

 private:
  std::int64_t column_of(double x) const;
  std::int64_t cell_key(std::int64_t column, std::int64_t row) const { return row * cells_per_side_ + column; }
  // A row's cells go to consecutive buckets from a hashed start, so the
  // three cells of a row that a query visits share cache lines as in a dense grid.
  std::uint32_t bucket_of(std::int64_t column, std::int64_t row) const {
    if (direct_) return static_cast<std::uint32_t>(cell_key(column, row));
    const auto start = static_cast<std::uint64_t>(row) * 0x9e3779b97f4a7c15ULL;
    return static_cast<std::uint32_t>(((start ^ (start >> 29)) + static_cast<std::uint64_t>(column)) & mask_);
  }
  static std::int64_t cells_per_side(double half_size, double cell_size);
  static std::uint32_t bucket_count(double half_size, double cell_size, int capacity);
  template <typename Visit>
  void visit_near(double x, double y, Visit&& visit, std::int64_t reach = 1) const;  // reach: cells each way

  double half_size_ = 0.0;
  double cell_size_ = 1.0;
  std::int64_t cells_per_side_ = 1;
  bool direct_ = true;  // dense: one bucket per cell, no hashing
  std::uint32_t mask_ = 0;
  std::vector<int> bucket_head_;  // first resource in each bucket, -1 if none
  std::vector<int> next_;         // next resource in the same bucket
  std::vector<int> previous_;     // previous resource in the same bucket (for unlinking)
  std::vector<std::int64_t> cell_;  // each resource's cell key (row * cells_per_side + column)
  std::vector<double> x_;
  std::vector<double> y_;
  std::vector<std::uint8_t> present_;
  int remaining_ = 0;
};

}  // namespace forage::sim
