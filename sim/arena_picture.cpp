#include "sim/arena_picture.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <cairo-svg.h>
#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "sim/shown_state.hpp"

namespace forage::sim {

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

struct Colour {
  double r, g, b;
};
// The browser viewer (tools/viewer/viewer.html) uses the same colours.
constexpr std::array<Colour, kShownStates> kStateColours = {{{0.17, 0.42, 0.85}, {0.54, 0.59, 0.66}, {0.61, 0.31, 0.82}, {0.94, 0.55, 0.0}}};
constexpr std::array<const char*, kShownStates> kStateNames = {"searching", "travelling", "returning", "carrying"};
constexpr std::array<Colour, 2> kStrategyColours = {{{0.11, 0.62, 0.56}, {0.84, 0.20, 0.42}}};
constexpr std::array<const char*, 2> kStrategyNames = {"on CPFA_u", "on CPFA_c"};
constexpr Colour kResource{0.18, 0.62, 0.27}, kPheromone{0.75, 0.15, 0.83}, kNest{0.95, 0.79, 0.30},
    kTrail{0.29, 0.44, 0.65}, kFloor{0.985, 0.985, 0.97}, kInk{0.1, 0.1, 0.1};

void set(cairo_t* cr, Colour colour, double alpha = 1.0) { cairo_set_source_rgba(cr, colour.r, colour.g, colour.b, alpha); }

void disc(cairo_t* cr, double x, double y, double radius) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, x, y, radius, 0, kTwoPi);
}

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

// Sizes that follow the image width, so any --pixels gives a legible picture.
struct Layout {
  double font;       // legend text size, pixels
  double margin;     // around the arena
  double title_band;
  double arena;      // side of the arena square, pixels
  double swatch;     // legend symbol size
};

Layout layout_for(int pixels) {
  Layout layout;
  layout.font = std::clamp(pixels / 60.0, 9.0, 16.0);
  layout.margin = std::max(6.0, pixels / 100.0);
  layout.title_band = 2.6 * layout.font + layout.margin;
  layout.arena = pixels - 2 * layout.margin;
  layout.swatch = layout.font;
  return layout;
}

struct Frame {
  double scale;   // pixels per metre
  double left, top;
  double half;    // metres
  double px(double x) const { return left + (x + half) * scale; }
  double py(double y) const { return top + (half - y) * scale; }
};

enum class Symbol { robot, carried, resource, pheromone, trail, nest };
struct LegendItem {
  Symbol symbol;
  Colour colour;
  std::string text;
};

std::vector<LegendItem> legend_items(RobotColouring colouring) {
  std::vector<LegendItem> items;
  if (colouring == RobotColouring::strategy)
    for (std::size_t i = 0; i < kStrategyNames.size(); ++i) items.push_back({Symbol::robot, kStrategyColours[i], std::string("robot ") + kStrategyNames[i]});
  else
    for (std::size_t i = 0; i < kStateNames.size(); ++i) items.push_back({Symbol::robot, kStateColours[i], std::string("robot ") + kStateNames[i]});
  items.push_back({Symbol::carried, kResource, "carried resource"});
  items.push_back({Symbol::resource, kResource, "resource"});
  items.push_back({Symbol::pheromone, kPheromone, "pheromone (opacity: weight)"});
  items.push_back({Symbol::trail, kTrail, "trail"});
  items.push_back({Symbol::nest, kNest, "nest"});
  return items;
}

struct PlacedItem {
  double x, y;  // top-left of the symbol, relative to the legend band
};

// Flow layout: items left to right, wrapping to new rows within the width.
std::vector<PlacedItem> place_legend(cairo_t* cr, const std::vector<LegendItem>& items, const Layout& layout, double width,
                                     int* rows) {
  cairo_set_font_size(cr, layout.font);
  std::vector<PlacedItem> placed;
  const double row_height = 1.6 * layout.font, gap = 1.2 * layout.font;
  double x = layout.margin, y = 0;
  *rows = 1;
  for (const LegendItem& item : items) {
    cairo_text_extents_t extents;
    cairo_text_extents(cr, item.text.c_str(), &extents);
    const double item_width = layout.swatch + 0.4 * layout.font + extents.x_advance;
    if (x > layout.margin && x + item_width > width - layout.margin) {
      x = layout.margin;
      y += row_height;
      ++*rows;
    }
    placed.push_back({x, y});
    x += item_width + gap;
  }
  return placed;
}

void draw_symbol(cairo_t* cr, const LegendItem& item, double x, double y, double size) {
  const double cx = x + size / 2, cy = y + size / 2, r = size / 2 * 0.85;
  cairo_set_line_width(cr, std::max(1.0, size / 10));
  switch (item.symbol) {
    case Symbol::robot:
      set(cr, item.colour);
      disc(cr, cx, cy, r);
      cairo_fill(cr);
      set(cr, kInk);
      cairo_move_to(cr, cx, cy);
      cairo_line_to(cr, x + size, cy);
      cairo_stroke(cr);
      break;
    case Symbol::carried:
      set(cr, kStateColours[static_cast<std::size_t>(ShownState::carrying)]);
      disc(cr, cx, cy, r);
      cairo_fill(cr);
      set(cr, item.colour);
      disc(cr, cx, cy, r * 0.5);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 1, 1, 1);
      cairo_stroke(cr);
      break;
    case Symbol::resource:
      set(cr, item.colour);
      disc(cr, cx, cy, r * 0.45);
      cairo_fill(cr);
      break;
    case Symbol::pheromone:
      set(cr, item.colour, 0.5);
      cairo_move_to(cr, x, y + size);
      cairo_line_to(cr, cx, cy);
      cairo_stroke(cr);
      set(cr, item.colour, 0.8);
      disc(cr, cx + r * 0.2, cy - r * 0.2, r * 0.7);
      cairo_fill(cr);
      break;
    case Symbol::trail:
      set(cr, item.colour, 0.7);
      cairo_move_to(cr, x, y + size * 0.8);
      cairo_curve_to(cr, x + size * 0.4, y, x + size * 0.6, y + size, x + size, y + size * 0.2);
      cairo_stroke(cr);
      break;
    case Symbol::nest:
      set(cr, item.colour);
      disc(cr, cx, cy, r);
      cairo_fill(cr);
      break;
  }
}

void draw_legend(cairo_t* cr, const std::vector<LegendItem>& items, const std::vector<PlacedItem>& placed,
                 const Layout& layout, double top) {
  cairo_set_font_size(cr, layout.font);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const double x = placed[i].x, y = top + placed[i].y;
    draw_symbol(cr, items[i], x, y, layout.swatch);
    set(cr, kInk);
    cairo_move_to(cr, x + layout.swatch + 0.4 * layout.font, y + 0.85 * layout.font);
    cairo_show_text(cr, items[i].text.c_str());
  }
}

// Shows `text` in the width, dropping the end (with an ellipsis) if it must.
void show_fitted(cairo_t* cr, std::string text, double x, double y, double width) {
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  while (extents.x_advance > width && text.size() > 4) {
    text.erase(text.size() - 4);
    text += "...";
    cairo_text_extents(cr, text.c_str(), &extents);
  }
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, text.c_str());
}

void draw_title(cairo_t* cr, const World& world, const PictureOptions& options, const Layout& layout) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, layout.font * 1.05);
  set(cr, kInk);
  const double width = options.pixels - 2 * layout.margin;
  show_fitted(cr, options.title, layout.margin, layout.margin + layout.font, width);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, layout.font);
  const int seconds = static_cast<int>(world.time());
  const std::string status = fmt::format("t = {}:{:02} ({} s)   delivered {}   left {}   pheromones {}", seconds / 60,
                                         seconds % 60, seconds, world.resources_delivered(),
                                         world.resources().remaining(), world.pheromones().active());
  show_fitted(cr, status, layout.margin, layout.margin + 2.3 * layout.font, width);
}

void draw_floor_and_nest(cairo_t* cr, const World& world, const Frame& frame) {
  const double half = frame.half;
  set(cr, kFloor);
  cairo_rectangle(cr, frame.px(-half), frame.py(half), 2 * half * frame.scale, 2 * half * frame.scale);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, 2);
  cairo_stroke(cr);
  set(cr, kNest);
  disc(cr, frame.px(0), frame.py(0), std::max(3.0, world.scenario().nest_radius * frame.scale));
  cairo_fill(cr);
}

void draw_resources(cairo_t* cr, const World& world, const Frame& frame) {
  const ResourceField& field = world.resources();
  const double radius = std::max(1.0, world.scenario().resource_radius * frame.scale);
  set(cr, kResource);
  for (int i = 0; i < field.placed(); ++i) {
    if (!field.present(i)) continue;
    disc(cr, frame.px(field.x(i)), frame.py(field.y(i)), radius);
  }
  cairo_fill(cr);
}

// A pheromone marks a trail from the nest to a site: a line and a disc whose
// opacity and size follow its weight.
void draw_pheromones(cairo_t* cr, const World& world, const Frame& frame, const Layout& layout) {
  const double unit = layout.font / 3;
  for (const Pheromone& pheromone : world.pheromones().pheromones()) {
    const double weight = PheromoneBoard::weight(pheromone, world.time());
    const double x = frame.px(pheromone.x), y = frame.py(pheromone.y);
    set(cr, kPheromone, 0.15 + 0.5 * weight);
    cairo_set_line_width(cr, std::max(1.0, unit * (0.3 + 0.7 * weight)));
    cairo_move_to(cr, frame.px(0), frame.py(0));
    cairo_line_to(cr, x, y);
    cairo_stroke(cr);
    set(cr, kPheromone, 0.25 + 0.65 * weight);
    disc(cr, x, y, unit * (1.2 + 2.4 * weight));
    cairo_fill(cr);
  }
}

void draw_trails(cairo_t* cr, const World& world, const Frame& frame) {
  set(cr, kTrail, 0.35);
  cairo_set_line_width(cr, 1.0);
  for (int robot = 0; robot < world.robot_count(); ++robot) {
    const auto trail = world.trail(robot);
    if (trail.size() < 2) continue;
    cairo_move_to(cr, frame.px(trail.front()[0]), frame.py(trail.front()[1]));
    for (const auto& point : trail) cairo_line_to(cr, frame.px(point[0]), frame.py(point[1]));
    cairo_line_to(cr, frame.px(world.robot_x(robot)), frame.py(world.robot_y(robot)));
    cairo_stroke(cr);
  }
}

Colour robot_colour(const World& world, int robot, RobotColouring colouring) {
  if (colouring == RobotColouring::strategy) return kStrategyColours[static_cast<std::size_t>(world.robot_strategy(robot))];
  const ShownState state = shown_state(world.robot_activity(robot), world.robot_carrying(robot));
  return kStateColours[static_cast<std::size_t>(state)];
}

void draw_robots(cairo_t* cr, const World& world, const Frame& frame, RobotColouring colouring) {
  const double radius = std::max(2.5, world.scenario().robot_radius * frame.scale);
  cairo_set_line_width(cr, std::max(1.0, radius / 5));
  for (int robot = 0; robot < world.robot_count(); ++robot) {
    const double x = frame.px(world.robot_x(robot)), y = frame.py(world.robot_y(robot));
    set(cr, robot_colour(world, robot, colouring));
    disc(cr, x, y, radius);
    cairo_fill(cr);
    const double heading = world.robot_heading(robot);
    set(cr, kInk);
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, x + 1.8 * radius * std::cos(heading), y - 1.8 * radius * std::sin(heading));
    cairo_stroke(cr);
    if (world.robot_carrying(robot)) {
      set(cr, kResource);
      disc(cr, x, y, std::max(1.5, 0.45 * radius));
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 1, 1, 1);
      cairo_stroke(cr);
    }
  }
}

// The largest of 1, 2, 5 x 10^k metres not over `metres`.
double nice_length(double metres) {
  const double power = std::pow(10.0, std::floor(std::log10(metres)));
  for (const double step : {5.0, 2.0, 1.0})
    if (step * power <= metres) return step * power;
  return power;
}

void draw_scale_bar(cairo_t* cr, const Frame& frame, const Layout& layout) {
  const double metres = nice_length(frame.half * 2 / 5);
  const double length = metres * frame.scale;
  const double x = frame.px(-frame.half) + layout.font, y = frame.py(-frame.half) - layout.font;
  cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
  cairo_rectangle(cr, x - layout.font / 2, y - 1.9 * layout.font, length + layout.font, 2.4 * layout.font);
  cairo_fill(cr);
  set(cr, kInk);
  cairo_set_line_width(cr, std::max(1.5, layout.font / 7));
  cairo_move_to(cr, x, y - layout.font / 2);
  cairo_line_to(cr, x, y);
  cairo_line_to(cr, x + length, y);
  cairo_line_to(cr, x + length, y - layout.font / 2);
  cairo_stroke(cr);
  const std::string label = metres >= 1 ? fmt::format("{:g} m", metres) : fmt::format("{:g} cm", metres * 100);
  cairo_set_font_size(cr, layout.font);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, label.c_str(), &extents);
  cairo_move_to(cr, x + (length - extents.x_advance) / 2, y - 0.6 * layout.font);
  cairo_show_text(cr, label.c_str());
}

int legend_rows(const PictureOptions& options, const Layout& layout) {
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> scratch(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1), cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(scratch.get()), cairo_destroy);
  cairo_select_font_face(cr.get(), "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  int rows = 0;
  place_legend(cr.get(), legend_items(options.colouring), layout, options.pixels, &rows);
  return rows;
}

double legend_band(const Layout& layout, int rows) { return rows * 1.6 * layout.font + layout.margin; }

}  // namespace

PictureSize picture_size(const PictureOptions& options) {
  const Layout layout = layout_for(options.pixels);
  const double height = layout.title_band + layout.arena + 2 * layout.margin + legend_band(layout, legend_rows(options, layout));
  const auto even = [](double value) { return (static_cast<int>(std::ceil(value)) + 1) / 2 * 2; };
  return {even(options.pixels), even(height)};
}

void draw_arena_picture(cairo_t* cr, const World& world, const PictureOptions& options) {
  const Layout layout = layout_for(options.pixels);
  const PictureSize size = picture_size(options);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  draw_title(cr, world, options, layout);
  const double half = world.scenario().half_size();
  const Frame frame{layout.arena / (2 * half), layout.margin, layout.title_band, half};
  draw_floor_and_nest(cr, world, frame);
  draw_pheromones(cr, world, frame, layout);
  draw_resources(cr, world, frame);
  draw_trails(cr, world, frame);
  draw_robots(cr, world, frame, options.colouring);
  draw_scale_bar(cr, frame, layout);
  const auto items = legend_items(options.colouring);
  int rows = 0;
  const auto placed = place_legend(cr, items, layout, size.width, &rows);
  draw_legend(cr, items, placed, layout, layout.title_band + layout.arena + layout.margin);
}

void write_arena_picture(const World& world, const std::string& path, const PictureOptions& options) {
  const PictureSize size = picture_size(options);
  // A path ending in .svg gets SVG (cairo's SVG surface), anything else PNG.
  const bool svg = path.size() >= 4 && path.compare(path.size() - 4, 4, ".svg") == 0;
  std::string bytes;
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      svg ? cairo_svg_surface_create_for_stream(append_bytes, &bytes, size.width, size.height)
          : cairo_image_surface_create(CAIRO_FORMAT_RGB24, size.width, size.height),
      cairo_surface_destroy);
  {
    std::unique_ptr<cairo_t, decltype(&cairo_destroy)> context(cairo_create(surface.get()), cairo_destroy);
    draw_arena_picture(context.get(), world, options);
  }
  if (svg) {
    cairo_surface_finish(surface.get());  // flushes the SVG into `bytes`
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error(path + ": cannot encode the SVG");
  } else if (cairo_surface_write_to_png_stream(surface.get(), append_bytes, &bytes) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(path + ": cannot encode the PNG");
  }
  write_file_atomically(path, bytes);
}

}  // namespace forage::sim
