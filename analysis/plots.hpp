#pragma once
// Pictures for papers and reports, drawn with cairo: box-and-whisker plots,
// line plots and grouped bar plots, as PNG and (optionally) SVG.
//
// Every file is rendered in memory and written with write_file_atomically
// (temporary file beside the target, fsync, rename), so a crash never leaves a
// half-written picture. A path that cannot be written gives std::runtime_error
// naming it; bad input (no groups, mismatched lengths, non-finite values) gives
// std::invalid_argument before anything is written. An empty path means "do
// not write that format".
#include <string>
#include <vector>

namespace forage::analysis {

// Pixels for PNG; the SVG has the same size in points. Text scales with it.
// From 400 x 300 to 20000 x 20000; std::invalid_argument outside.
struct PlotSize {
  int width = 1000;
  int height = 600;
};

// One box of a box plot: a label under the axis and its samples (any order).
struct BoxGroup {
  std::string label;
  std::vector<double> samples;
};

// One line of a line plot, or one colour of bars of a grouped bar plot.
struct Series {
  std::string name;
  std::vector<double> values;
  // Line plots only, optional: a shaded band from band_low to band_high
  // around the line (both empty, or both as long as values).
  std::vector<double> band_low = {};
  std::vector<double> band_high = {};
  // Line plots only: a guide (a target or a tolerance), not data. It is drawn
  // thin, grey and dashed, without markers, and takes no colour from the data.
  bool guide = false;
};

// Box-and-whisker per group, left to right in the given order: box from Q1 to
// Q3 with the median as a line, Tukey whiskers (1.5 IQR), outliers as small
// circles, the mean as a diamond; a legend row says what each mark is, and each
// label carries its sample size. Quartiles as analysis::summarise (R type 7).
// A group with no samples is shown as "no data". Needs at least one group.
void box_plot(const std::string& title, const std::string& y_label,
              const std::vector<BoxGroup>& groups, const std::string& path_png,
              const std::string& path_svg, PlotSize size = {});

// One line per series over shared x values (e.g. best and mean fitness per
// generation), with a legend; a series with a band gets it shaded in its colour. Every series must have x.size() values; a NaN
// value leaves a gap in its line. x must be finite and non-empty.
void line_plot(const std::string& title, const std::string& x_label, const std::string& y_label,
               const std::vector<double>& x, const std::vector<Series>& series,
               const std::string& path_png, const std::string& path_svg = {},
               PlotSize size = {});

// Bars grouped by category, one bar per series in each group, for shares:
// values must lie in [0, 1] and are drawn on a 0–100% axis with the percentage
// written above each bar. A NaN value is drawn as "n/a". Every series must have
// categories.size() values.
void grouped_bar_plot(const std::string& title, const std::string& y_label,
                      const std::vector<std::string>& categories, const std::vector<Series>& series,
                      const std::string& path_png, const std::string& path_svg = {},
                      PlotSize size = {});

// Round tick values (1, 2 or 5 times a power of ten apart) covering [low, high],
// about target_count of them: the first tick <= low, the last >= high. Exposed
// for tests and for callers that draw their own axes.
std::vector<double> nice_ticks(double low, double high, int target_count = 6);

}  // namespace forage::analysis
