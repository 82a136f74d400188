#pragma once
// The resources lying in the arena, in a uniform grid so that finding the one
// in reach or counting those around a pickup costs the same for 1,280 or
// 128,000 resources. Resources are referred to by index; a picked-up one is
// unlinked from its cell. Memory is sized once (configure) and reused.
#include <cstdint>
#include <vector>

namespace forage::sim {

class ResourceField {
 public:
  // `half_size`: half the arena side (metres); `cell_size` >= every query radius.
  void configure(double half_size, double cell_size, int capacity);
  void clear();

  int add(double x, double y);
  void remove(int index);
  bool present(int index) const { return present_[static_cast<std::size_t>(index)] != 0; }

  // The lowest-index present resource within `radius` of (x, y), or -1. With
  // `nearest`, also the distance of the nearest present resource in the
  // surrounding cells when it is closer than *nearest.
  int find_within(double x, double y, double radius, double* nearest = nullptr) const;
  // Present resources within `radius` of (x, y), not counting `excluded`.
  int count_within(double x, double y, double radius, int excluded = -1) const;

  int remaining() const { return remaining_; }
  int placed() const { return static_cast<int>(x_.size()); }
  double x(int index) const { return x_[static_cast<std::size_t>(index)]; }
  double y(int index) const { return y_[static_cast<std::size_t>(index)]; }

 private:
  int cell_of(double x, double y) const;
  template <typename Visit>
  void visit_near(double x, double y, Visit&& visit) const;

  double half_size_ = 0.0;
  double cell_size_ = 1.0;
  int cells_per_side_ = 1;
  std::vector<int> cell_head_;  // first resource in each cell, -1 if none
  std::vector<int> next_;       // next resource in the same cell
  std::vector<int> previous_;   // previous resource in the same cell (for unlinking)
  std::vector<double> x_;
  std::vector<double> y_;
  std::vector<std::uint8_t> present_;
  int remaining_ = 0;
};

}  // namespace forage::sim
