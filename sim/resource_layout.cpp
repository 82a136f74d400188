#include "sim/resource_layout.hpp"

#include <charconv>
#include <cmath>
#include <string_view>
#include <unordered_map>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/input_error.hpp"

namespace forage::sim {

namespace {

std::string_view trimmed(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
}

// The number in `field`, or an InputError naming the line and the column.
double coordinate(std::string_view field, const char* column, const std::string& path, int line) {
  const std::string_view text = trimmed(field);
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size())
    throw_input_error(path, line, fmt::format("{} must be a number (metres), got '{}'", column, text));
  if (!std::isfinite(value))
    throw_input_error(path, line, fmt::format("{} must be a finite number (metres), got '{}'", column, text));
  return value == 0.0 ? 0.0 : value;  // -0 is 0
}

// Resources by grid cell of side `spacing`, for the spacing check: a
// resource closer than `spacing` to another lies in one of its 3 x 3 cells.
class SpacingGrid {
 public:
  explicit SpacingGrid(double spacing) : cell_(spacing) {}
  // The line of a resource closer than the spacing to (x, y), or 0.
  int too_close(double x, double y, const ResourceLayout& layout, const std::vector<int>& lines) const {
    const std::int64_t column = column_of(x), row = column_of(y);
    const double reach = cell_ - kLayoutTolerance;
    for (std::int64_t dc = -1; dc <= 1; ++dc)
      for (std::int64_t dr = -1; dr <= 1; ++dr) {
        const auto found = cells_.find(key(column + dc, row + dr));
        if (found == cells_.end()) continue;
        for (const int index : found->second) {
          const double dx = layout.x[static_cast<std::size_t>(index)] - x;
          const double dy = layout.y[static_cast<std::size_t>(index)] - y;
          if (dx * dx + dy * dy < reach * reach) return lines[static_cast<std::size_t>(index)];
        }
      }
    return 0;
  }
  void add(double x, double y, int index) { cells_[key(column_of(x), column_of(y))].push_back(index); }

 private:
  std::int64_t column_of(double coordinate) const { return static_cast<std::int64_t>(std::floor(coordinate / cell_)); }
  static std::int64_t key(std::int64_t column, std::int64_t row) { return column * (std::int64_t{1} << 32) + row; }
  double cell_;
  std::unordered_map<std::int64_t, std::vector<int>> cells_;
};

void check_rules(double x, double y, const LayoutRules& rules, const std::string& path, int line) {
  if (std::abs(x) > rules.limit + kLayoutTolerance || std::abs(y) > rules.limit + kLayoutTolerance)
    throw_input_error(path, line,
                      fmt::format("the resource at ({}, {}) lies outside the placement area, |x| and |y| at most "
                                  "{} m (arena_size / 2 - resource_wall_margin); raise arena_size or lower "
                                  "resource_wall_margin, or move it",
                                  x, y, rules.limit));
  const double clearance = rules.nest_clearance - kLayoutTolerance;
  if (clearance > 0 && x * x + y * y < clearance * clearance)
    throw_input_error(path, line,
                      fmt::format("the resource at ({}, {}) lies {:.4g} m from the nest centre, inside "
                                  "nest_clearance = {} m; lower nest_clearance (not below nest_radius), or move it",
                                  x, y, std::hypot(x, y), rules.nest_clearance));
}

}  // namespace

ResourceLayout read_resource_layout(const std::string& path, const LayoutRules& rules, int most) {
  const std::string text = read_whole_file(path, kMaxLayoutFileBytes);
  ResourceLayout layout;
  layout.file = path;
  layout.hash = content_hash(text);
  SpacingGrid grid(rules.spacing);
  std::vector<int> lines;  // each resource's line, for the spacing error
  bool header_seen = false;
  int line = 0;
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view content = trimmed(std::string_view(text).substr(start, end - start));
    start = end + 1;
    ++line;
    if (content.empty() || content.front() == '#') continue;
    if (!header_seen) {
      if (content != "x,y")
        throw_input_error(path, line, fmt::format("expected the header 'x,y' (a line per resource follows), got '{}'",
                                                  content));
      header_seen = true;
      continue;
    }
    const std::size_t comma = content.find(',');
    if (comma == std::string_view::npos || content.find(',', comma + 1) != std::string_view::npos)
      throw_input_error(path, line, fmt::format("expected two numbers x,y, got '{}'", content));
    const double x = coordinate(content.substr(0, comma), "x", path, line);
    const double y = coordinate(content.substr(comma + 1), "y", path, line);
    check_rules(x, y, rules, path, line);
    if (const int other = grid.too_close(x, y, layout, lines))
      throw_input_error(path, line,
                        fmt::format("the resource at ({}, {}) is closer than resource_spacing = {} m to the one on "
                                    "line {}; lower resource_spacing, or move it",
                                    x, y, rules.spacing, other));
    if (layout.count() == most)
      throw_input_error(path, line, fmt::format("more than {} resources (the most a scenario may hold)", most));
    grid.add(x, y, layout.count());
    lines.push_back(line);
    layout.x.push_back(x);
    layout.y.push_back(y);
  }
  if (!header_seen) throw_input_error(path, 0, "empty: expected the header 'x,y' and a line per resource");
  if (layout.x.empty()) throw_input_error(path, 0, "no resources: expected a line x,y per resource after the header");
  return layout;
}

}  // namespace forage::sim
