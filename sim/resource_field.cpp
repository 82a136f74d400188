#include "sim/resource_field.hpp"

#include <algorithm>
#include <cmath>

namespace forage::sim {

void ResourceField::configure(double half_size, double cell_size, int capacity) {
  half_size_ = half_size;
  cell_size_ = cell_size;
  cells_per_side_ = std::max(1, static_cast<int>(std::ceil(2.0 * half_size / cell_size)));
  cell_head_.assign(static_cast<std::size_t>(cells_per_side_) * static_cast<std::size_t>(cells_per_side_), -1);
  for (auto* array : {&next_, &previous_}) array->reserve(static_cast<std::size_t>(capacity));
  x_.reserve(static_cast<std::size_t>(capacity));
  y_.reserve(static_cast<std::size_t>(capacity));
  present_.reserve(static_cast<std::size_t>(capacity));
  clear();
}

void ResourceField::clear() {
  std::fill(cell_head_.begin(), cell_head_.end(), -1);
  next_.clear();
  previous_.clear();
  x_.clear();
  y_.clear();
  present_.clear();
  remaining_ = 0;
}

int ResourceField::cell_of(double x, double y) const {
  const int column = std::clamp(static_cast<int>((x + half_size_) / cell_size_), 0, cells_per_side_ - 1);
  const int row = std::clamp(static_cast<int>((y + half_size_) / cell_size_), 0, cells_per_side_ - 1);
  return row * cells_per_side_ + column;
}

int ResourceField::add(double x, double y) {
  const int index = static_cast<int>(x_.size());
  const int cell = cell_of(x, y);
  const int head = cell_head_[static_cast<std::size_t>(cell)];
  x_.push_back(x);
  y_.push_back(y);
  present_.push_back(1);
  next_.push_back(head);
  previous_.push_back(-1);
  if (head >= 0) previous_[static_cast<std::size_t>(head)] = index;
  cell_head_[static_cast<std::size_t>(cell)] = index;
  ++remaining_;
  return index;
}

void ResourceField::remove(int index) {
  const auto i = static_cast<std::size_t>(index);
  if (!present_[i]) return;
  present_[i] = 0;
  --remaining_;
  const int before = previous_[i];
  const int after = next_[i];
  if (before >= 0)
    next_[static_cast<std::size_t>(before)] = after;
  else
    cell_head_[static_cast<std::size_t>(cell_of(x_[i], y_[i]))] = after;
  if (after >= 0) previous_[static_cast<std::size_t>(after)] = before;
}

template <typename Visit>
void ResourceField::visit_near(double x, double y, Visit&& visit) const {
  const int column = std::clamp(static_cast<int>((x + half_size_) / cell_size_), 0, cells_per_side_ - 1);
  const int row = std::clamp(static_cast<int>((y + half_size_) / cell_size_), 0, cells_per_side_ - 1);
  const int row_end = std::min(row + 1, cells_per_side_ - 1);
  const int column_end = std::min(column + 1, cells_per_side_ - 1);
  for (int r = std::max(row - 1, 0); r <= row_end; ++r)
    for (int c = std::max(column - 1, 0); c <= column_end; ++c)
      for (int index = cell_head_[static_cast<std::size_t>(r * cells_per_side_ + c)]; index >= 0;
           index = next_[static_cast<std::size_t>(index)])
        visit(index);
}

int ResourceField::find_within(double x, double y, double radius, double* nearest) const {
  int found = -1;
  const double radius_squared = radius * radius;
  double nearest_squared = nearest ? *nearest * *nearest : 0.0;
  visit_near(x, y, [&](int index) {
    const double dx = x_[static_cast<std::size_t>(index)] - x;
    const double dy = y_[static_cast<std::size_t>(index)] - y;
    const double distance_squared = dx * dx + dy * dy;
    if (distance_squared <= radius_squared && (found < 0 || index < found)) found = index;
    nearest_squared = std::min(nearest_squared, distance_squared);
  });
  if (nearest) *nearest = std::sqrt(nearest_squared);
  return found;
}

int ResourceField::count_within(double x, double y, double radius, int excluded) const {
  int count = 0;
  const double radius_squared = radius * radius;
  visit_near(x, y, [&](int index) {
    const double dx = x_[static_cast<std::size_t>(index)] - x;
    const double dy = y_[static_cast<std::size_t>(index)] - y;
    if (index != excluded && dx * dx + dy * dy <= radius_squared) ++count;
  });
  return count;
}

}  // namespace forage::sim
