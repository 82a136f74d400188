#pragma once
// A picture of the arena at one moment: nest, resources left, robots (carrying
// ones filled), their recent trails and the active pheromones. Researchers
// look at it to trust the model. Kept out of forage_sim so the simulator does
// not depend on cairo.
#include <string>

#include "sim/world.hpp"

namespace forage::sim {

struct PictureOptions {
  int pixels = 1000;  // side of the square image
  std::string title;
};

// Writes an SVG when `path` ends in .svg, else a PNG (atomically); throws
// std::runtime_error naming the path on failure.
void write_arena_picture(const World& world, const std::string& path, const PictureOptions& options);

}  // namespace forage::sim
