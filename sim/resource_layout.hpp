#pragma once
// Starting resources read from a file (the scenario setting resources_file,
// docs/model.md section 3): a field map, or the layout an ARGoS run started
// from (tools/argos/trace.sh --layout-out). The file is a CSV with the header
// `x,y` and a line per resource, in metres, the arena centred on the nest at
// (0, 0); empty lines and lines starting with `#` are skipped.
#include <cstdint>
#include <string>
#include <vector>

namespace forage::sim {

struct ResourceLayout {
  std::string file;  // the path it was read from, absolute
  std::string hash;  // content_hash of the file's bytes ("xxh64:" and 16 hex digits)
  std::vector<double> x, y;
  int count() const { return static_cast<int>(x.size()); }
};

// The placement rules every resource of a layout obeys, the same as the
// distributions' (sim/placement.cpp): inside the placement area, out of the
// nest's clearance, and at least `spacing` from every other resource.
struct LayoutRules {
  double limit = 0.0;           // |x|, |y| <= limit (arena_size / 2 - resource_wall_margin)
  double nest_clearance = 0.0;  // distance from the nest centre >= this
  double spacing = 0.0;         // resource_spacing
};

// Files are written to 9 significant digits (trace.sh), so a resource that
// obeyed a rule in the simulator that wrote it may break it by 1e-8 m; the
// rules are checked with this margin (a micron).
inline constexpr double kLayoutTolerance = 1e-6;
// At most this many bytes (10 million resources at 50 characters a line).
inline constexpr std::int64_t kMaxLayoutFileBytes = std::int64_t{512} << 20;

// Reads and checks `path` (already absolute). Every fault is an InputError
// naming the file and line and what was expected: a missing or empty file, a
// header other than x,y, a line without two numbers, a number that is not
// finite, a resource breaking a rule (naming the setting that would admit it)
// or more resources than `most`.
ResourceLayout read_resource_layout(const std::string& path, const LayoutRules& rules, int most);

}  // namespace forage::sim
