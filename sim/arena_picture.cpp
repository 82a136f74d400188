#include "sim/arena_picture.hpp"

#include <cairo.h>
#include <cairo-svg.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "core/atomic_file.hpp"

namespace forage::sim {

namespace {

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

struct Frame {
  double scale;   // pixels per metre
  double margin;  // pixels
  double half;    // metres
  double px(double x) const { return margin + (x + half) * scale; }
  double py(double y) const { return margin + (half - y) * scale; }
};

void draw_resources(cairo_t* cr, const World& world, const Frame& frame) {
  const ResourceField& field = world.resources();
  const double radius = std::max(1.0, world.scenario().resource_radius * frame.scale);
  cairo_set_source_rgb(cr, 0.10, 0.55, 0.20);
  for (int i = 0; i < field.placed(); ++i) {
    if (!field.present(i)) continue;
    cairo_new_sub_path(cr);
    cairo_arc(cr, frame.px(field.x(i)), frame.py(field.y(i)), radius, 0, 2 * std::numbers::pi);
  }
  cairo_fill(cr);
}

void draw_pheromones(cairo_t* cr, const World& world, const Frame& frame) {
  for (const Pheromone& pheromone : world.pheromones().pheromones()) {
    const double weight = PheromoneBoard::weight(pheromone, world.time());
    cairo_set_source_rgba(cr, 0.85, 0.25, 0.85, 0.25 + 0.6 * weight);
    cairo_new_sub_path(cr);
    cairo_arc(cr, frame.px(pheromone.x), frame.py(pheromone.y), 4 + 8 * weight, 0, 2 * std::numbers::pi);
    cairo_fill(cr);
  }
}

void draw_robots(cairo_t* cr, const World& world, const Frame& frame) {
  const double radius = std::max(2.5, world.scenario().robot_radius * frame.scale);
  cairo_set_line_width(cr, 1.0);
  for (int robot = 0; robot < world.robot_count(); ++robot) {
    const auto trail = world.trail(robot);
    if (trail.size() > 1) {
      cairo_set_source_rgba(cr, 0.2, 0.3, 0.8, 0.35);
      cairo_move_to(cr, frame.px(trail.front()[0]), frame.py(trail.front()[1]));
      for (const auto& point : trail) cairo_line_to(cr, frame.px(point[0]), frame.py(point[1]));
      cairo_line_to(cr, frame.px(world.robot_x(robot)), frame.py(world.robot_y(robot)));
      cairo_stroke(cr);
    }
  }
  for (int robot = 0; robot < world.robot_count(); ++robot) {
    const double x = frame.px(world.robot_x(robot)), y = frame.py(world.robot_y(robot));
    cairo_new_sub_path(cr);
    cairo_arc(cr, x, y, radius, 0, 2 * std::numbers::pi);
    if (world.robot_carrying(robot))
      cairo_set_source_rgb(cr, 0.95, 0.55, 0.05);
    else
      cairo_set_source_rgb(cr, 0.15, 0.25, 0.75);
    cairo_fill(cr);
    const double heading = world.robot_heading(robot);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, x + 2 * radius * std::cos(heading), y - 2 * radius * std::sin(heading));
    cairo_stroke(cr);
  }
}

void draw_legend(cairo_t* cr, const World& world, const PictureOptions& options, double width) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 15);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, 10, 20);
  cairo_show_text(cr, options.title.c_str());
  const std::string status =
      fmt::format("t = {:.0f} s   delivered {}   left {}   pheromones {}   (blue: robot, orange: carrying, green: "
                  "resource, magenta: pheromone, lines: last trail)",
                  world.time(), world.resources_delivered(), world.resources().remaining(),
                  world.pheromones().active());
  cairo_set_font_size(cr, 12);
  cairo_move_to(cr, 10, 38);
  cairo_show_text(cr, status.c_str());
  (void)width;
}

}  // namespace

void write_arena_picture(const World& world, const std::string& path, const PictureOptions& options) {
  const int size = options.pixels;
  const double top = 48;
  // A path ending in .svg gets SVG (cairo's SVG surface), anything else PNG.
  const bool svg = path.size() >= 4 && path.compare(path.size() - 4, 4, ".svg") == 0;
  std::string bytes;
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      svg ? cairo_svg_surface_create_for_stream(append_bytes, &bytes, size, size + top)
          : cairo_image_surface_create(CAIRO_FORMAT_RGB24, size, size + static_cast<int>(top)),
      cairo_surface_destroy);
  {
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> context(cairo_create(surface.get()), cairo_destroy);
  cairo_t* cr = context.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  draw_legend(cr, world, options, size);
  cairo_translate(cr, 0, top);
  const double half = world.scenario().half_size();
  const Frame frame{(size - 20.0) / (2 * half), 10.0, half};
  cairo_set_source_rgb(cr, 0.97, 0.97, 0.94);
  cairo_rectangle(cr, frame.px(-half), frame.py(half), 2 * half * frame.scale, 2 * half * frame.scale);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, 2);
  cairo_stroke(cr);
  cairo_set_source_rgba(cr, 0.9, 0.8, 0.2, 0.8);
  cairo_arc(cr, frame.px(0), frame.py(0), std::max(3.0, world.scenario().nest_radius * frame.scale), 0,
            2 * std::numbers::pi);
  cairo_fill(cr);
  draw_pheromones(cr, world, frame);
  draw_resources(cr, world, frame);
  draw_robots(cr, world, frame);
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
