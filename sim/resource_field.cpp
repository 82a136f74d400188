#include "sim/resource_field.hpp"

#include <algorithm>
#include <cmath>

namespace forage::sim {

std::int64_t ResourceField::cells_per_side(double half_size, double cell_size) {
  return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(2.0 * half_size / cell_size)));
}

std::uint32_t ResourceField::bucket_count(double half_size, double cell_size, int capacity) {
  const std::int64_t side = cells_per_side(half_size, cell_size);
  if (side <= kDirectCells / side) return static_cast<std::uint32_t>(side * side);
  // >= 4 buckets a resource: occupied cells are at most one a resource, so
  // chains stay short (cells sharing a bucket cost one skipped entry each).
  std::uint32_t buckets = 256;
  while (buckets < 4u * static_cast<std::uint32_t>(std::max(capacity, 0)) && buckets < (1u << 31)) buckets *= 2;
  return buckets;
}

std::int64_t ResourceField::bytes_for(double half_size, double cell_size, int capacity) {
  const auto per_resource = static_cast<std::int64_t>(2 * sizeof(int) + sizeof(std::int64_t) + 2 * sizeof(double) +
                                                      sizeof(std::uint8_t));
  return static_cast<std::int64_t>(bucket_count(half_size, cell_size, capacity)) *
             static_cast<std::int64_t>(sizeof(int)) +
         per_resource * capacity;
}

void ResourceField::configure(double half_size, double cell_size, int capacity) {
  half_size_ = half_size;
  cell_size_ = cell_size;
  cells_per_side_ = cells_per_side(half_size, cell_size);
  direct_ = cells_per_side_ <= kDirectCells / cells_per_side_;
  const std::uint32_t buckets = bucket_count(half_size, cell_size, capacity);
  mask_ = buckets - 1;  // used only when hashing (then a power of two)
  bucket_head_.assign(buckets, -1);
  for (auto* array : {&next_, &previous_}) array->reserve(static_cast<std::size_t>(capacity));
  cell_.reserve(static_cast<std::size_t>(capacity));
  x_.reserve(static_cast<std::size_t>(capacity));
  y_.reserve(static_cast<std::size_t>(capacity));
  present_.reserve(static_cast<std::size_t>(capacity));
  clear();
}

void ResourceField::clear() {
  std::fill(bucket_head_.begin(), bucket_head_.end(), -1);
  next_.clear();
  previous_.clear();
  cell_.clear();
  x_.clear();
  y_.clear();
  present_.clear();
  remaining_ = 0;
}

std::int64_t ResourceField::column_of(double coordinate) const {
  return std::clamp(static_cast<std::int64_t>((coordinate + half_size_) / cell_size_), std::int64_t{0},
                    cells_per_side_ - 1);
}

int ResourceField::add(double x, double y) {
  const int index = static_cast<int>(x_.size());
  const std::int64_t column = column_of(x), row = column_of(y);
  const std::int64_t key = cell_key(column, row);
  const std::uint32_t bucket = bucket_of(column, row);
  const int head = bucket_head_[bucket];
  x_.push_back(x);
  y_.push_back(y);
  cell_.push_back(key);
  present_.push_back(1);
  next_.push_back(head);
  previous_.push_back(-1);
  if (head >= 0) previous_[static_cast<std::size_t>(head)] = index;
  bucket_head_[bucket] = index;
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
    bucket_head_[bucket_of(cell_[i] % cells_per_side_, cell_[i] / cells_per_side_)] = after;
  if (after >= 0) previous_[static_cast<std::size_t>(after)] = before;
}

template <typename Visit>
void ResourceField::visit_near(double x, double y, Visit&& visit, std::int64_t reach) const {
  const std::int64_t column = column_of(x);
  const std::int64_t row = column_of(y);
  const std::int64_t row_end = std::min(row + reach, cells_per_side_ - 1);
  const std::int64_t column_end = std::min(column + reach, cells_per_side_ - 1);
  for (std::int64_t r = std::max<std::int64_t>(row - reach, 0); r <= row_end; ++r)
    for (std::int64_t c = std::max<std::int64_t>(column - reach, 0); c <= column_end; ++c) {
      const std::int64_t key = cell_key(c, r);
      for (int index = bucket_head_[bucket_of(c, r)]; index >= 0; index = next_[static_cast<std::size_t>(index)])
        if (direct_ || cell_[static_cast<std::size_t>(index)] == key) visit(index);
    }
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
  // A radius wider than a cell (an ADMA reading's region) looks further out.
  const auto reach = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(radius / cell_size_)));
  visit_near(x, y, [&](int index) {
    const double dx = x_[static_cast<std::size_t>(index)] - x;
    const double dy = y_[static_cast<std::size_t>(index)] - y;
    if (index != excluded && dx * dx + dy * dy <= radius_squared) ++count;
  }, reach);
  return count;
}

}  // namespace forage::sim
