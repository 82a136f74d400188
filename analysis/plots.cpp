#include "analysis/plots.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "analysis/statistics.hpp"
#include "core/atomic_file.hpp"

namespace forage::analysis {

namespace {

constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------
// Colours: the Okabe–Ito palette, distinguishable with colour-blindness and
// in greyscale print when combined with dash patterns.

struct Colour {
  double r, g, b;
};

constexpr Colour rgb(unsigned value) {
  return {((value >> 16) & 0xFF) / 255.0, ((value >> 8) & 0xFF) / 255.0, (value & 0xFF) / 255.0};
}

constexpr std::array<Colour, 8> kPalette = {rgb(0x0072B2), rgb(0xE69F00), rgb(0x009E73), rgb(0xCC79A7),
                                            rgb(0x56B4E9), rgb(0xD55E00), rgb(0xF0E442), rgb(0x000000)};
constexpr Colour kInk = rgb(0x222222);
constexpr Colour kGrey = rgb(0x666666);
constexpr Colour kGrid = rgb(0xE3E3E3);
constexpr Colour kMeanMark = rgb(0xB2182B);

Colour palette(std::size_t index) { return kPalette[index % kPalette.size()]; }

Colour darker(Colour c, double factor = 0.65) { return {c.r * factor, c.g * factor, c.b * factor}; }

// ---------------------------------------------------------------------------
// A thin layer over cairo for text placement and shapes. Sizes given to it
// are in "design pixels" of a 1000 x 600 picture and scaled by `scale`.

struct Rect {
  double left = 0, top = 0, right = 0, bottom = 0;
  double width() const { return right - left; }
  double height() const { return bottom - top; }
};

class Painter {
 public:
  Painter(cairo_t* cr, double scale) : cr_(cr), scale_(scale) {}

  cairo_t* cr() const { return cr_; }
  double px(double design_pixels) const { return design_pixels * scale_; }

  void font(double size, bool bold = false) {
    cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, px(size));
  }

  // Largest size <= `size` (down to 60% of it) at which `text` fits in `max_width`.
  void fit_font(double size, bool bold, const std::string& text, double max_width) {
    for (double s = size; s >= size * 0.6; s -= 0.5) {
      font(s, bold);
      if (text_width(text) <= max_width) return;
    }
  }

  double text_width(const std::string& text) const {
    cairo_text_extents_t extents;
    cairo_text_extents(cr_, text.c_str(), &extents);
    return extents.x_advance;
  }

  // Height of a line of text in the current font (ascent + descent).
  double line_height() const {
    cairo_font_extents_t extents;
    cairo_font_extents(cr_, &extents);
    return extents.ascent + extents.descent;
  }

  // Draws `text` so that the point (x, y) sits at fraction `h` of its width
  // (0 left, 0.5 centre, 1 right) and fraction `v` of its line height (0 top,
  // 0.5 middle, 1 bottom), the whole rotated by `angle` radians about (x, y).
  void text(double x, double y, const std::string& text, double h, double v, double angle = 0.0) {
    cairo_font_extents_t extents;
    cairo_font_extents(cr_, &extents);
    const double width = text_width(text);
    cairo_save(cr_);
    cairo_translate(cr_, x, y);
    cairo_rotate(cr_, angle);
    cairo_move_to(cr_, -h * width, -v * (extents.ascent + extents.descent) + extents.ascent);
    cairo_show_text(cr_, text.c_str());
    cairo_restore(cr_);
  }

  void colour(Colour c, double alpha = 1.0) { cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha); }

  void line(double x0, double y0, double x1, double y1, double width, Colour c) {
    cairo_move_to(cr_, x0, y0);
    cairo_line_to(cr_, x1, y1);
    cairo_set_line_width(cr_, px(width));
    colour(c);
    cairo_stroke(cr_);
  }

  void diamond(double cx, double cy, double half) {
    cairo_move_to(cr_, cx, cy - half);
    cairo_line_to(cr_, cx + half, cy);
    cairo_line_to(cr_, cx, cy + half);
    cairo_line_to(cr_, cx - half, cy);
    cairo_close_path(cr_);
  }

 private:
  cairo_t* cr_;
  double scale_;
};

// ---------------------------------------------------------------------------
// Axes.

double nice_number(double value, bool round) {
  const double exponent = std::floor(std::log10(value));
  const double fraction = value / std::pow(10.0, exponent);
  double nice;
  if (round) {
    nice = fraction < 1.5 ? 1 : fraction < 3 ? 2 : fraction < 7 ? 5 : 10;
  } else {
    nice = fraction <= 1 ? 1 : fraction <= 2 ? 2 : fraction <= 5 ? 5 : 10;
  }
  return nice * std::pow(10.0, exponent);
}

std::vector<double> ticks_with_step(double low, double high, double step) {
  // A small tolerance so that 0.3 / 0.1 = 2.9999... still starts at 0.3.
  const auto first = static_cast<long long>(std::floor(low / step + 1e-9));
  const auto last = static_cast<long long>(std::ceil(high / step - 1e-9));
  std::vector<double> ticks;
  for (long long k = first; k <= std::max(last, first + 1); ++k) {
    const double value = static_cast<double>(k) * step;
    ticks.push_back(std::abs(value) < step * 1e-9 ? 0.0 : value);
  }
  return ticks;
}

std::vector<double> ticks_min_step(double low, double high, int target_count, double min_step) {
  if (!std::isfinite(low) || !std::isfinite(high)) {
    throw std::invalid_argument(fmt::format("axis range [{}, {}] is not finite", low, high));
  }
  if (high < low) std::swap(low, high);
  if (high == low) {
    const double pad = low == 0.0 ? 1.0 : std::abs(low) * 0.1;
    low -= pad;
    high += pad;
  }
  target_count = std::max(target_count, 2);
  const double step = std::max(nice_number((high - low) / (target_count - 1), true), min_step);
  return ticks_with_step(low, high, step);
}

// The number of decimals that shows every multiple of `step` exactly.
int decimals_for(double step) {
  if (step >= 1.0) return 0;
  return static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
}

struct Axis {
  double low = 0.0;
  double high = 1.0;
  std::vector<double> ticks;
  std::function<std::string(double)> label;

  // Maps a value to a pixel between `pixel_low` (at low) and `pixel_high` (at high).
  double map(double value, double pixel_low, double pixel_high) const {
    return pixel_low + (value - low) / (high - low) * (pixel_high - pixel_low);
  }
};

// An axis whose ends are the outer ticks around [low, high] padded by
// `padding` of the range (so no mark sits on the frame).
Axis numeric_axis(double low, double high, double padding, double min_step = 0.0) {
  const double range = high - low;
  if (range > 0.0) {
    // Padding never takes an axis across zero: counts stay on a 0-based axis.
    low = low >= 0.0 ? std::max(0.0, low - padding * range) : low - padding * range;
    high = high <= 0.0 ? std::min(0.0, high + padding * range) : high + padding * range;
  }
  Axis axis;
  // Round steps can overshoot the data a lot (data 290..1050 on a 200..1200
  // axis); more, finer ticks waste less of the picture. Take the first of 6, 8
  // or 10 ticks that leaves the data at least 80% of the axis, else the tightest.
  double best_ratio = std::numeric_limits<double>::infinity();
  for (const int target : {6, 8, 10}) {
    std::vector<double> ticks = ticks_min_step(low, high, target, min_step);
    const double ratio = high > low ? (ticks.back() - ticks.front()) / (high - low) : 1.0;
    if (ratio < best_ratio) {
      best_ratio = ratio;
      axis.ticks = std::move(ticks);
    }
    if (ratio <= 1.0 / 0.8) break;
  }
  axis.low = axis.ticks.front();
  axis.high = axis.ticks.back();
  const double step = axis.ticks.size() > 1 ? axis.ticks[1] - axis.ticks[0] : 1.0;
  const int decimals = decimals_for(step);
  axis.label = [decimals](double value) { return fmt::format("{:.{}f}", value, decimals); };
  return axis;
}

// ---------------------------------------------------------------------------
// Shared page layout: title, legend row(s), y axis on the left, the plot area.

constexpr double kTitleSize = 20;
constexpr double kAxisLabelSize = 16;
constexpr double kTickSize = 13.5;
constexpr double kLegendSize = 13.5;
constexpr double kPad = 14;
constexpr double kTickLength = 5;

struct LegendItem {
  std::function<void(Painter&, double cx, double cy)> symbol;
  std::string text;
};

constexpr double kLegendSymbolWidth = 26;
constexpr double kLegendGap = 6;
constexpr double kLegendSpacing = 24;

// Lays the legend out in centred rows within [left, right] starting at `top`;
// draws it when `draw`. Returns its height.
double legend(Painter& p, const std::vector<LegendItem>& items, double left, double right, double top,
              bool draw) {
  if (items.empty()) return 0.0;
  p.font(kLegendSize);
  const double row_height = p.line_height() * 1.25;
  std::vector<std::vector<std::size_t>> rows(1);
  std::vector<double> row_widths(1, 0.0);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const double width = p.px(kLegendSymbolWidth + kLegendGap) + p.text_width(items[i].text);
    const double spacing = rows.back().empty() ? 0.0 : p.px(kLegendSpacing);
    if (!rows.back().empty() && row_widths.back() + spacing + width > right - left) {
      rows.emplace_back();
      row_widths.push_back(0.0);
    }
    row_widths.back() += (rows.back().empty() ? 0.0 : p.px(kLegendSpacing)) + width;
    rows.back().push_back(i);
  }
  if (draw) {
    for (std::size_t r = 0; r < rows.size(); ++r) {
      double x = (left + right) / 2.0 - row_widths[r] / 2.0;
      const double cy = top + (static_cast<double>(r) + 0.5) * row_height;
      for (const std::size_t i : rows[r]) {
        cairo_save(p.cr());
        items[i].symbol(p, x + p.px(kLegendSymbolWidth) / 2.0, cy);
        cairo_restore(p.cr());
        p.font(kLegendSize);
        p.colour(kInk);
        p.text(x + p.px(kLegendSymbolWidth + kLegendGap), cy, items[i].text, 0.0, 0.5);
        x += p.px(kLegendSymbolWidth + kLegendGap) + p.text_width(items[i].text) + p.px(kLegendSpacing);
      }
    }
  }
  return row_height * static_cast<double>(rows.size());
}

// The decorations every plot shares. `prepare` computes where the plot area
// goes (given the space the x labels need below it); `draw_*` draw the parts.
class Page {
 public:
  Page(Painter& painter, PlotSize size, std::string title, std::string y_label, Axis y_axis,
       std::vector<LegendItem> legend_items)
      : p_(painter),
        size_(size),
        title_(std::move(title)),
        y_label_(std::move(y_label)),
        y_(std::move(y_axis)),
        legend_(std::move(legend_items)) {}

  const Axis& y_axis() const { return y_; }

  // The plot area's left and right edges (they do not depend on the x labels).
  void prepare_horizontal(double extra_right = 0.0) {
    p_.font(kAxisLabelSize);
    const double y_label_height = y_label_.empty() ? 0.0 : p_.line_height();
    p_.font(kTickSize);
    double widest_tick = 0.0;
    for (const double tick : y_.ticks) widest_tick = std::max(widest_tick, p_.text_width(y_.label(tick)));
    area_.left = p_.px(kPad) + y_label_height + p_.px(kPad * 0.6) + widest_tick + p_.px(kTickLength + 4);
    area_.right = size_.width - std::max(p_.px(kPad * 1.5), extra_right + p_.px(kPad * 0.5));
  }

  void widen_left(double extra) { area_.left += extra; }

  // The plot area's top and bottom, given the height the x tick labels need.
  void prepare_vertical(double x_labels_height, const std::string& x_label) {
    p_.fit_font(kTitleSize, true, title_, size_.width - 2 * p_.px(kPad));
    title_height_ = title_.empty() ? 0.0 : p_.line_height();
    legend_top_ = p_.px(kPad) + title_height_ + p_.px(kPad * 0.5);
    const double legend_height = legend(p_, legend_, p_.px(kPad), size_.width - p_.px(kPad), legend_top_, false);
    area_.top = legend_top_ + legend_height + p_.px(kPad * 0.8);
    p_.font(kAxisLabelSize);
    const double x_label_height = x_label.empty() ? 0.0 : p_.line_height() + p_.px(kPad * 0.6);
    area_.bottom = size_.height - p_.px(kPad) - x_label_height - x_labels_height - p_.px(kTickLength + 4);
    if (area_.height() < p_.px(60) || area_.width() < p_.px(60)) {
      throw std::invalid_argument(fmt::format(
          "plot '{}': a {} x {} picture leaves no room for the data beside its labels", title_, size_.width,
          size_.height));
    }
  }

  const Rect& area() const { return area_; }
  double y(double value) const { return y_.map(value, area_.bottom, area_.top); }
  // Where the x tick labels start (below the tick marks).
  double x_labels_top() const { return area_.bottom + p_.px(kTickLength + 4); }

  void draw_background() {
    p_.colour(rgb(0xFFFFFF));
    cairo_paint(p_.cr());
  }

  // Horizontal grid lines, y ticks and their labels, the y axis label.
  void draw_y_axis() {
    for (const double tick : y_.ticks) {
      const double yy = y(tick);
      p_.line(area_.left, yy, area_.right, yy, 1.0, kGrid);
      p_.line(area_.left - p_.px(kTickLength), yy, area_.left, yy, 1.2, kInk);
      p_.font(kTickSize);
      p_.colour(kInk);
      p_.text(area_.left - p_.px(kTickLength + 4), yy, y_.label(tick), 1.0, 0.5);
    }
    if (!y_label_.empty()) {
      p_.fit_font(kAxisLabelSize, false, y_label_, area_.height());
      p_.colour(kInk);
      p_.text(p_.px(kPad), (area_.top + area_.bottom) / 2.0, y_label_, 0.5, 0.0, -kPi / 2.0);
    }
  }

  void draw_x_label(const std::string& x_label) {
    if (x_label.empty()) return;
    p_.fit_font(kAxisLabelSize, false, x_label, size_.width - 2 * p_.px(kPad));
    p_.colour(kInk);
    p_.text((area_.left + area_.right) / 2.0, size_.height - p_.px(kPad), x_label, 0.5, 1.0);
  }

  // Title, legend and the frame around the plot area (drawn last, over the data).
  void draw_decorations() {
    if (!title_.empty()) {
      p_.fit_font(kTitleSize, true, title_, size_.width - 2 * p_.px(kPad));
      p_.colour(kInk);
      p_.text(size_.width / 2.0, p_.px(kPad), title_, 0.5, 0.0);
    }
    legend(p_, legend_, p_.px(kPad), size_.width - p_.px(kPad), legend_top_, true);
    cairo_rectangle(p_.cr(), area_.left, area_.top, area_.width(), area_.height());
    cairo_set_line_width(p_.cr(), p_.px(1.2));
    p_.colour(kInk);
    cairo_stroke(p_.cr());
  }

  void clip_to_area() {
    cairo_rectangle(p_.cr(), area_.left, area_.top, area_.width(), area_.height());
    cairo_clip(p_.cr());
  }

 private:
  Painter& p_;
  PlotSize size_;
  std::string title_;
  std::string y_label_;
  Axis y_;
  std::vector<LegendItem> legend_;
  Rect area_;
  double title_height_ = 0.0;
  double legend_top_ = 0.0;
};

// Category labels under the plot area, one per slot, rotated when the widest
// does not fit its slot. `second_lines` (optional, same size) are drawn
// smaller and grey under each label when there is room.
class CategoryLabels {
 public:
  CategoryLabels(std::vector<std::string> labels, std::vector<std::string> second_lines)
      : labels_(std::move(labels)), second_(std::move(second_lines)) {}

  // Decides rotation for slots of `slot_width`; returns the height needed and
  // how far the labels reach left of the first slot's centre.
  double prepare(Painter& p, double slot_width) {
    p.font(kTickSize);
    double widest = 0.0;
    for (const auto& label : labels_) widest = std::max(widest, p.text_width(label));
    p.font(kTickSize * 0.85);
    double widest_second = 0.0;
    for (const auto& line : second_) widest_second = std::max(widest_second, p.text_width(line));
    rotated_ = std::max(widest, widest_second) > slot_width * 0.92;
    p.font(kTickSize);
    const double line = p.line_height();
    if (!rotated_) {
      p.font(kTickSize * 0.85);
      return line + (second_.empty() ? 0.0 : p.line_height());
    }
    double tallest = 0.0;
    reach_left_ = 0.0;
    for (std::size_t i = 0; i < labels_.size(); ++i) {
      const double width = p.text_width(rotated_text(i));
      tallest = std::max(tallest, width * std::sin(kAngle) + line * std::cos(kAngle));
      reach_left_ = std::max(reach_left_, width * std::cos(kAngle) - (static_cast<double>(i) + 0.5) * slot_width);
    }
    return tallest;
  }

  // How far the rotated labels would stick out left of the plot area.
  double reach_left() const { return reach_left_; }

  void draw(Painter& p, const std::vector<double>& centres, double top) {
    for (std::size_t i = 0; i < labels_.size(); ++i) {
      p.colour(kInk);
      p.font(kTickSize);
      if (rotated_) {
        // Right end of the text at the tick, reading up to the right.
        p.text(centres[i] + p.px(2), top + p.px(3), rotated_text(i), 1.0, 0.3, -kAngle);
        continue;
      }
      p.text(centres[i], top, labels_[i], 0.5, 0.0);
      if (!second_.empty()) {
        const double below = top + p.line_height();
        p.font(kTickSize * 0.85);
        p.colour(kGrey);
        p.text(centres[i], below, second_[i], 0.5, 0.0);
      }
    }
  }

 private:
  static constexpr double kAngle = 35.0 * kPi / 180.0;
  std::string rotated_text(std::size_t i) const {
    return second_.empty() ? labels_[i] : fmt::format("{} ({})", labels_[i], second_[i]);
  }

  std::vector<std::string> labels_;
  std::vector<std::string> second_;
  bool rotated_ = false;
  double reach_left_ = 0.0;
};

// ---------------------------------------------------------------------------
// Rendering to memory and writing atomically.

using DrawFunction = std::function<void(cairo_t*)>;

struct SurfaceDeleter {
  void operator()(cairo_surface_t* surface) const { cairo_surface_destroy(surface); }
};
struct ContextDeleter {
  void operator()(cairo_t* context) const { cairo_destroy(context); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void check(cairo_status_t status, const std::string& path, const char* what) {
  if (status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(fmt::format("{}: cannot {} the plot: {}", path, what, cairo_status_to_string(status)));
  }
}

void draw_on(cairo_surface_t* surface, const DrawFunction& draw, const std::string& path) {
  check(cairo_surface_status(surface), path, "create a surface for");
  const ContextPtr context(cairo_create(surface));
  check(cairo_status(context.get()), path, "create a drawing context for");
  draw(context.get());
  check(cairo_status(context.get()), path, "draw");
}

std::string render_png(PlotSize size, const DrawFunction& draw, const std::string& path) {
  const SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, size.width, size.height));
  draw_on(surface.get(), draw, path);
  std::string bytes;
  check(cairo_surface_write_to_png_stream(surface.get(), append_to_string, &bytes), path, "encode");
  return bytes;
}

std::string render_svg(PlotSize size, const DrawFunction& draw, const std::string& path) {
  std::string bytes;
  const SurfacePtr surface(cairo_svg_surface_create_for_stream(append_to_string, &bytes, size.width, size.height));
  draw_on(surface.get(), draw, path);
  cairo_surface_finish(surface.get());  // flushes the whole document into `bytes`
  check(cairo_surface_status(surface.get()), path, "encode");
  return bytes;
}

void write_output(const std::string& path, const std::string& bytes) {
  try {
    write_file_atomically(path, bytes);
  } catch (const std::exception& error) {
    throw std::runtime_error(fmt::format("cannot write the plot {}: {}", path, error.what()));
  }
}

void write_plot(PlotSize size, const DrawFunction& draw, const std::string& path_png,
                const std::string& path_svg) {
  if (!path_png.empty()) write_output(path_png, render_png(size, draw, path_png));
  if (!path_svg.empty()) write_output(path_svg, render_svg(size, draw, path_svg));
}

void check_size(PlotSize size) {
  if (size.width < 400 || size.height < 300 || size.width > 20000 || size.height > 20000) {
    throw std::invalid_argument(fmt::format(
        "plot size {} x {} is outside 400 x 300 .. 20000 x 20000 pixels", size.width, size.height));
  }
}

double scale_for(PlotSize size) {
  // Text below ~11 px is hard to read, so small pictures keep at least 80% of
  // the design sizes (labels then rotate or shrink to fit).
  return std::clamp(std::min(size.width / 1000.0, size.height / 600.0), 0.8, 8.0);
}

// Evenly spaced slot centres across the plot area.
std::vector<double> slot_centres(const Rect& area, std::size_t count) {
  std::vector<double> centres(count);
  const double slot = area.width() / static_cast<double>(count);
  for (std::size_t i = 0; i < count; ++i) centres[i] = area.left + (static_cast<double>(i) + 0.5) * slot;
  return centres;
}

}  // namespace

std::vector<double> nice_ticks(double low, double high, int target_count) {
  return ticks_min_step(low, high, target_count, 0.0);
}

// ---------------------------------------------------------------------------
// Box plot.

void box_plot(const std::string& title, const std::string& y_label, const std::vector<BoxGroup>& groups,
              const std::string& path_png, const std::string& path_svg, PlotSize size) {
  check_size(size);
  if (groups.empty()) throw std::invalid_argument(fmt::format("box plot '{}': no groups to draw", title));
  std::vector<std::optional<Summary>> summaries;
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  for (const auto& group : groups) {
    if (group.samples.empty()) {
      summaries.emplace_back();
      continue;
    }
    try {
      summaries.emplace_back(summarise(group.samples));
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument(fmt::format("box plot '{}', group '{}': {}", title, group.label, error.what()));
    }
    low = std::min(low, summaries.back()->min);
    high = std::max(high, summaries.back()->max);
  }
  if (!std::isfinite(low)) {
    low = 0.0;
    high = 1.0;
  }
  const Axis y_axis = numeric_axis(low, high, 0.04);

  std::vector<std::string> labels;
  std::vector<std::string> counts;
  for (const auto& group : groups) {
    labels.push_back(group.label);
    counts.push_back(fmt::format("n = {}", group.samples.size()));
  }

  std::vector<LegendItem> legend_items = {
      {[](Painter& p, double cx, double cy) {
         p.diamond(cx, cy, p.px(6));
         p.colour(kMeanMark);
         cairo_fill_preserve(p.cr());
         cairo_set_line_width(p.cr(), p.px(1));
         p.colour(rgb(0xFFFFFF));
         cairo_stroke(p.cr());
       },
       "mean"},
      {[](Painter& p, double cx, double cy) { p.line(cx - p.px(11), cy, cx + p.px(11), cy, 2.5, rgb(0x000000)); },
       "median"},
      {[](Painter& p, double cx, double cy) {
         cairo_rectangle(p.cr(), cx - p.px(11), cy - p.px(6), p.px(22), p.px(12));
         p.colour(kGrey, 0.25);
         cairo_fill_preserve(p.cr());
         cairo_set_line_width(p.cr(), p.px(1.2));
         p.colour(kInk);
         cairo_stroke(p.cr());
       },
       "box: quartiles Q1\u2013Q3"},
      {[](Painter& p, double cx, double cy) {
         p.line(cx - p.px(11), cy, cx + p.px(11), cy, 1.4, kInk);
         p.line(cx - p.px(11), cy - p.px(5), cx - p.px(11), cy + p.px(5), 1.4, kInk);
         p.line(cx + p.px(11), cy - p.px(5), cx + p.px(11), cy + p.px(5), 1.4, kInk);
       },
       "whiskers: furthest value within 1.5 IQR"},
      {[](Painter& p, double cx, double cy) {
         cairo_new_sub_path(p.cr());
         cairo_arc(p.cr(), cx, cy, p.px(3.2), 0, 2 * kPi);
         cairo_set_line_width(p.cr(), p.px(1.2));
         p.colour(kInk);
         cairo_stroke(p.cr());
       },
       "outlier"},
  };

  const DrawFunction draw = [&](cairo_t* cr) {
    Painter p(cr, scale_for(size));
    Page page(p, size, title, y_label, y_axis, legend_items);
    page.prepare_horizontal();
    CategoryLabels category_labels(labels, counts);
    double slot = page.area().width() / static_cast<double>(groups.size());
    double labels_height = category_labels.prepare(p, slot);
    if (category_labels.reach_left() > page.area().left - p.px(kPad)) {
      page.widen_left(category_labels.reach_left() - page.area().left + p.px(kPad));
      slot = page.area().width() / static_cast<double>(groups.size());
      labels_height = category_labels.prepare(p, slot);
    }
    page.prepare_vertical(labels_height, "");
    page.draw_background();
    page.draw_y_axis();

    const Rect& area = page.area();
    const std::vector<double> centres = slot_centres(area, groups.size());
    const double box_width = std::min(slot * 0.55, p.px(90));
    for (std::size_t i = 0; i < groups.size(); ++i) {
      const double cx = centres[i];
      p.line(cx, area.bottom, cx, area.bottom + p.px(kTickLength), 1.2, kInk);
      if (!summaries[i]) {
        p.font(kTickSize);
        p.colour(kGrey);
        p.text(cx, (area.top + area.bottom) / 2.0, "no data", 0.5, 0.5);
        continue;
      }
      const Summary& s = *summaries[i];
      const Colour colour = palette(i);
      // Whiskers and their caps.
      const double cap = box_width * 0.45;
      p.line(cx, page.y(s.whisker_low), cx, page.y(s.q1), 1.4, kInk);
      p.line(cx, page.y(s.q3), cx, page.y(s.whisker_high), 1.4, kInk);
      p.line(cx - cap / 2, page.y(s.whisker_low), cx + cap / 2, page.y(s.whisker_low), 1.4, kInk);
      p.line(cx - cap / 2, page.y(s.whisker_high), cx + cap / 2, page.y(s.whisker_high), 1.4, kInk);
      // Box.
      const double box_top = page.y(s.q3);
      const double box_bottom = page.y(s.q1);
      cairo_rectangle(cr, cx - box_width / 2, box_top, box_width, std::max(box_bottom - box_top, p.px(1)));
      p.colour(colour, 0.45);
      cairo_fill_preserve(cr);
      cairo_set_line_width(cr, p.px(1.4));
      p.colour(darker(colour));
      cairo_stroke(cr);
      // Median.
      p.line(cx - box_width / 2, page.y(s.median), cx + box_width / 2, page.y(s.median), 2.5, rgb(0x000000));
      // Outliers.
      for (const double value : s.outliers) {
        cairo_new_sub_path(cr);
        cairo_arc(cr, cx, page.y(value), p.px(3.2), 0, 2 * kPi);
      }
      cairo_set_line_width(cr, p.px(1.2));
      p.colour(kInk);
      cairo_stroke(cr);
      // Mean.
      p.diamond(cx, page.y(s.mean), p.px(6));
      p.colour(kMeanMark);
      cairo_fill_preserve(cr);
      cairo_set_line_width(cr, p.px(1));
      p.colour(rgb(0xFFFFFF));
      cairo_stroke(cr);
    }
    category_labels.draw(p, centres, page.x_labels_top());
    page.draw_decorations();
  };
  write_plot(size, draw, path_png, path_svg);
}

// ---------------------------------------------------------------------------
// Line plot.

namespace {

const std::array<std::vector<double>, 4> kDashes = {
    std::vector<double>{}, std::vector<double>{9, 4}, std::vector<double>{2, 3},
    std::vector<double>{9, 3, 2, 3}};

constexpr Colour kGuide = rgb(0x777777);
constexpr double kGuideWidth = 1.4;

void set_guide_dash(Painter& p) {
  const double pattern[] = {p.px(6), p.px(4)};
  cairo_set_dash(p.cr(), pattern, 2, 0);
}

void set_dash(Painter& p, std::size_t index) {
  const auto& pattern = kDashes[index % kDashes.size()];
  std::vector<double> scaled;
  for (const double d : pattern) scaled.push_back(p.px(d));
  cairo_set_dash(p.cr(), scaled.data(), static_cast<int>(scaled.size()), 0);
}

}  // namespace

void line_plot(const std::string& title, const std::string& x_label, const std::string& y_label,
               const std::vector<double>& x, const std::vector<Series>& series, const std::string& path_png,
               const std::string& path_svg, PlotSize size) {
  check_size(size);
  if (x.empty()) throw std::invalid_argument(fmt::format("line plot '{}': no x values", title));
  if (series.empty()) throw std::invalid_argument(fmt::format("line plot '{}': no series to draw", title));
  for (const double value : x) {
    if (!std::isfinite(value)) {
      throw std::invalid_argument(fmt::format("line plot '{}': an x value is not finite", title));
    }
  }
  double y_low = std::numeric_limits<double>::infinity();
  double y_high = -y_low;
  for (const auto& s : series) {
    if (s.values.size() != x.size()) {
      throw std::invalid_argument(fmt::format("line plot '{}': series '{}' has {} values for {} x values", title,
                                              s.name, s.values.size(), x.size()));
    }
    if (s.band_low.size() != s.band_high.size() || (!s.band_low.empty() && s.band_low.size() != x.size()))
      throw std::invalid_argument(fmt::format("line plot '{}': series '{}' has a band of {} and {} values for {} x values",
                                              title, s.name, s.band_low.size(), s.band_high.size(), x.size()));
    for (const auto* values : {&s.values, &s.band_low, &s.band_high}) {
      for (const double value : *values) {
        if (std::isinf(value)) {
          throw std::invalid_argument(fmt::format("line plot '{}': series '{}' has an infinite value", title, s.name));
        }
        if (std::isfinite(value)) {
          y_low = std::min(y_low, value);
          y_high = std::max(y_high, value);
        }
      }
    }
  }
  if (!std::isfinite(y_low)) {
    y_low = 0.0;
    y_high = 1.0;
  }
  const auto [x_min, x_max] = std::minmax_element(x.begin(), x.end());
  const bool integral_x = std::all_of(x.begin(), x.end(), [](double v) { return v == std::floor(v); });
  // Generations and other counts get whole-number ticks.
  const Axis x_axis = numeric_axis(*x_min, *x_max, 0.0, integral_x ? 1.0 : 0.0);
  const Axis y_axis = numeric_axis(y_low, y_high, 0.05);
  const bool markers = x.size() <= 40;

  // Data series take the palette's colours and dashes in order; guides skip it.
  std::vector<std::size_t> look(series.size());
  for (std::size_t j = 0, data = 0; j < series.size(); ++j) look[j] = series[j].guide ? 0 : data++;
  std::vector<LegendItem> legend_items;
  for (std::size_t j = 0; j < series.size(); ++j) {
    if (series[j].guide) {
      legend_items.push_back({[](Painter& p, double cx, double cy) {
                                set_guide_dash(p);
                                p.line(cx - p.px(12), cy, cx + p.px(12), cy, kGuideWidth, kGuide);
                                cairo_set_dash(p.cr(), nullptr, 0, 0);
                              },
                              series[j].name});
      continue;
    }
    const std::size_t k = look[j];
    legend_items.push_back({[k, markers](Painter& p, double cx, double cy) {
                              set_dash(p, k);
                              p.line(cx - p.px(12), cy, cx + p.px(12), cy, 2.2, palette(k));
                              if (markers) {
                                cairo_arc(p.cr(), cx, cy, p.px(3), 0, 2 * kPi);
                                cairo_fill(p.cr());
                              }
                            },
                            series[j].name});
  }

  const DrawFunction draw = [&](cairo_t* cr) {
    Painter p(cr, scale_for(size));
    Page page(p, size, title, y_label, y_axis, legend_items);
    p.font(kTickSize);
    page.prepare_horizontal(p.text_width(x_axis.label(x_axis.ticks.back())) / 2.0);
    p.font(kTickSize);
    page.prepare_vertical(p.line_height(), x_label);
    page.draw_background();
    page.draw_y_axis();
    const Rect& area = page.area();
    auto px_x = [&](double value) { return x_axis.map(value, area.left, area.right); };
    for (const double tick : x_axis.ticks) {
      const double xx = px_x(tick);
      p.line(xx, area.top, xx, area.bottom, 1.0, kGrid);
      p.line(xx, area.bottom, xx, area.bottom + p.px(kTickLength), 1.2, kInk);
      p.font(kTickSize);
      p.colour(kInk);
      p.text(xx, page.x_labels_top(), x_axis.label(tick), 0.5, 0.0);
    }
    page.draw_x_label(x_label);

    cairo_save(cr);
    page.clip_to_area();
    // Bands first, under every line.
    for (std::size_t j = 0; j < series.size(); ++j) {
      const auto& s = series[j];
      if (s.band_low.empty() || s.guide) continue;
      bool open = false;
      for (std::size_t i = 0; i <= x.size(); ++i) {
        const bool gap = i == x.size() || std::isnan(s.band_low[i]) || std::isnan(s.band_high[i]);
        if (gap) {
          if (open) {
            // Close the run back along the high edge.
            std::size_t k = i;
            while (k-- > 0 && !(std::isnan(s.band_low[k]) || std::isnan(s.band_high[k]))) {
              cairo_line_to(cr, px_x(x[k]), page.y(s.band_high[k]));
              if (k == 0) break;
            }
            cairo_close_path(cr);
            p.colour(palette(look[j]), 0.18);
            cairo_fill(cr);
            open = false;
          }
          continue;
        }
        if (open) {
          cairo_line_to(cr, px_x(x[i]), page.y(s.band_low[i]));
        } else {
          cairo_move_to(cr, px_x(x[i]), page.y(s.band_low[i]));
          open = true;
        }
      }
    }
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    for (std::size_t j = 0; j < series.size(); ++j) {
      const auto& values = series[j].values;
      bool drawing = false;
      for (std::size_t i = 0; i < x.size(); ++i) {
        if (std::isnan(values[i])) {
          drawing = false;
          continue;
        }
        if (drawing) {
          cairo_line_to(cr, px_x(x[i]), page.y(values[i]));
        } else {
          cairo_move_to(cr, px_x(x[i]), page.y(values[i]));
          drawing = true;
        }
      }
      if (series[j].guide) {
        set_guide_dash(p);
        cairo_set_line_width(cr, p.px(kGuideWidth));
        p.colour(kGuide);
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0);
        continue;
      }
      set_dash(p, look[j]);
      cairo_set_line_width(cr, p.px(2.2));
      p.colour(palette(look[j]));
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
      if (markers) {
        for (std::size_t i = 0; i < x.size(); ++i) {
          if (std::isnan(values[i])) continue;
          cairo_new_sub_path(cr);
          cairo_arc(cr, px_x(x[i]), page.y(values[i]), p.px(3), 0, 2 * kPi);
        }
        cairo_fill(cr);
      }
    }
    cairo_restore(cr);
    page.draw_decorations();
  };
  write_plot(size, draw, path_png, path_svg);
}

// ---------------------------------------------------------------------------
// Grouped bar plot.

void grouped_bar_plot(const std::string& title, const std::string& y_label,
                      const std::vector<std::string>& categories, const std::vector<Series>& series,
                      const std::string& path_png, const std::string& path_svg, PlotSize size) {
  check_size(size);
  if (categories.empty()) throw std::invalid_argument(fmt::format("bar plot '{}': no categories", title));
  if (series.empty()) throw std::invalid_argument(fmt::format("bar plot '{}': no series to draw", title));
  for (const auto& s : series) {
    if (s.values.size() != categories.size()) {
      throw std::invalid_argument(fmt::format("bar plot '{}': series '{}' has {} values for {} categories", title,
                                              s.name, s.values.size(), categories.size()));
    }
    for (const double value : s.values) {
      if (!std::isnan(value) && !(value >= 0.0 && value <= 1.0)) {
        throw std::invalid_argument(
            fmt::format("bar plot '{}': series '{}' has {}, outside the share range [0, 1]", title, s.name, value));
      }
    }
  }
  // 0–100% in steps of 20%, with headroom above 100% for the value labels.
  Axis y_axis;
  y_axis.ticks = nice_ticks(0.0, 1.0, 6);
  y_axis.low = 0.0;
  y_axis.high = 1.1;
  y_axis.label = [](double value) { return fmt::format("{:.0f}%", value * 100.0); };

  std::vector<LegendItem> legend_items;
  for (std::size_t j = 0; j < series.size(); ++j) {
    legend_items.push_back({[j](Painter& p, double cx, double cy) {
                              cairo_rectangle(p.cr(), cx - p.px(8), cy - p.px(6), p.px(16), p.px(12));
                              p.colour(palette(j));
                              cairo_fill(p.cr());
                            },
                            series[j].name});
  }

  const DrawFunction draw = [&](cairo_t* cr) {
    Painter p(cr, scale_for(size));
    Page page(p, size, title, y_label, y_axis, legend_items);
    page.prepare_horizontal();
    CategoryLabels category_labels(categories, {});
    double slot = page.area().width() / static_cast<double>(categories.size());
    double labels_height = category_labels.prepare(p, slot);
    if (category_labels.reach_left() > page.area().left - p.px(kPad)) {
      page.widen_left(category_labels.reach_left() - page.area().left + p.px(kPad));
      slot = page.area().width() / static_cast<double>(categories.size());
      labels_height = category_labels.prepare(p, slot);
    }
    page.prepare_vertical(labels_height, "");
    page.draw_background();
    page.draw_y_axis();

    const Rect& area = page.area();
    const std::vector<double> centres = slot_centres(area, categories.size());
    const double group_width = std::min(slot * 0.8, p.px(60) * static_cast<double>(series.size()));
    const double bar_width = group_width / static_cast<double>(series.size());
    for (std::size_t i = 0; i < categories.size(); ++i) {
      p.line(centres[i], area.bottom, centres[i], area.bottom + p.px(kTickLength), 1.2, kInk);
      for (std::size_t j = 0; j < series.size(); ++j) {
        const double value = series[j].values[i];
        const double left = centres[i] - group_width / 2 + static_cast<double>(j) * bar_width;
        const double centre = left + bar_width / 2;
        p.font(kTickSize * 0.85);
        if (std::isnan(value)) {
          p.colour(kGrey);
          if (p.text_width("n/a") <= bar_width) p.text(centre, area.bottom - p.px(3), "n/a", 0.5, 1.0);
          continue;
        }
        const double top = page.y(value);
        // A hair's gap between neighbouring bars keeps them apart in print.
        cairo_rectangle(cr, left + p.px(1), top, bar_width - p.px(2), area.bottom - top);
        p.colour(palette(j));
        cairo_fill(cr);
        std::string text = fmt::format("{:.1f}%", value * 100.0);
        if (p.text_width(text) > bar_width) text = fmt::format("{:.0f}%", value * 100.0);
        if (p.text_width(text) <= bar_width + p.px(4)) {
          p.colour(kInk);
          p.text(centre, top - p.px(3), text, 0.5, 1.0);
        }
      }
    }
    category_labels.draw(p, centres, page.x_labels_top());
    page.draw_decorations();
  };
  write_plot(size, draw, path_png, path_svg);
}

}  // namespace forage::analysis
