#pragma once
// A picture of the arena at one moment: nest, resources left, robots (by
// state or by ADMA strategy, carried resources), their recent trails, the
// active pheromones by weight, a legend laid out to fit the width, a scale
// bar. PNG stills and video frames come from the same drawing code. Kept out
// of forage_sim so the simulator does not depend on cairo.
#include <string>

#include <cairo.h>

#include "sim/world.hpp"

namespace forage::sim {

enum class RobotColouring { state, strategy };

struct PictureOptions {
  int pixels = 1000;  // width of the image; the arena is a square this wide
  std::string title;
  RobotColouring colouring = RobotColouring::state;
};

// The image size for `options` (the legend band below the arena grows with
// the rows it needs at that width); both even, for video encoders.
struct PictureSize {
  int width = 0, height = 0;
};
PictureSize picture_size(const PictureOptions& options);

// Draws the whole picture onto `cr`, whose surface is picture_size() big.
void draw_arena_picture(cairo_t* cr, const World& world, const PictureOptions& options);

// Writes an SVG when `path` ends in .svg, else a PNG (atomically); throws
// std::runtime_error naming the path on failure.
void write_arena_picture(const World& world, const std::string& path, const PictureOptions& options);

}  // namespace forage::sim
