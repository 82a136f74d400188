// Plots: the files appear, are valid PNG/SVG of the asked-for size, bad input
// is refused before anything is written, and a failed write leaves no file.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/plots.hpp"

namespace fa = forage::analysis;
namespace fs = std::filesystem;

// fontconfig (used by cairo to find fonts) keeps process-wide allocations that
// LeakSanitizer reports as leaks in FORAGE_SANITIZE builds; they are not ours.
// Only read by LeakSanitizer; an unused function otherwise.
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }

namespace {

// A fresh empty directory per test, removed afterwards.
class AnalysisPlots : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    directory_ = fs::temp_directory_path() /
                 ("forage_analysis_plots_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(directory_);
    fs::create_directories(directory_);
  }
  void TearDown() override { fs::remove_all(directory_); }

  std::string path(const std::string& name) const { return (directory_ / name).string(); }

  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(directory_)) names.push_back(entry.path().filename().string());
    return names;
  }

  fs::path directory_;
};

std::string read_bytes(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

std::uint32_t big_endian(const std::string& bytes, std::size_t offset) {
  std::uint32_t value = 0;
  for (std::size_t i = 0; i < 4; ++i) value = (value << 8) | static_cast<unsigned char>(bytes[offset + i]);
  return value;
}

// Checks the PNG signature and reads the IHDR width and height.
void expect_png(const std::string& path, std::uint32_t width, std::uint32_t height) {
  ASSERT_TRUE(fs::exists(path)) << path;
  const std::string bytes = read_bytes(path);
  ASSERT_GT(bytes.size(), 33u) << path;
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << path;
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  EXPECT_EQ(big_endian(bytes, 16), width);
  EXPECT_EQ(big_endian(bytes, 20), height);
  EXPECT_GT(bytes.size(), 5000u) << "suspiciously small picture " << path;
}

void expect_svg(const std::string& path) {
  ASSERT_TRUE(fs::exists(path)) << path;
  const std::string text = read_bytes(path);
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("</svg>"), std::string::npos) << "SVG document not finished";
}

std::vector<fa::BoxGroup> sample_groups() {
  std::vector<fa::BoxGroup> groups;
  const std::vector<std::string> names = {"ADMA", "CPFA_u", "CPFA_c", "DDSA"};
  for (std::size_t g = 0; g < names.size(); ++g) {
    fa::BoxGroup group{names[g], {}};
    for (int i = 0; i < 40; ++i) group.samples.push_back(500.0 + 40.0 * g + 25.0 * std::sin(i * 1.7 + g));
    group.samples.push_back(900.0);  // an outlier
    groups.push_back(group);
  }
  return groups;
}

}  // namespace

TEST_F(AnalysisPlots, BoxPlotWritesPngAndSvg) {
  fa::box_plot("Delivered, uniform", "resources delivered", sample_groups(), path("box.png"), path("box.svg"));
  expect_png(path("box.png"), 1000, 600);
  expect_svg(path("box.svg"));
  // Nothing else (no temporary files) is left beside them.
  EXPECT_EQ(entries().size(), 2u);
}

TEST_F(AnalysisPlots, BoxPlotHonoursSizeAndEmptyGroupsAndSkipsEmptyPaths) {
  auto groups = sample_groups();
  groups.push_back({"no runs", {}});
  groups.push_back({"one run", {42.0}});
  fa::box_plot("Small", "y", groups, path("small.png"), "", {640, 400});
  expect_png(path("small.png"), 640, 400);
  EXPECT_EQ(entries().size(), 1u);
}

TEST_F(AnalysisPlots, BoxPlotReplacesAnExistingFile) {
  { std::ofstream(path("box.png")) << "old contents"; }
  fa::box_plot("Again", "y", sample_groups(), path("box.png"), "");
  expect_png(path("box.png"), 1000, 600);
}

TEST_F(AnalysisPlots, LinePlotWritesPng) {
  std::vector<double> generations, best, mean;
  for (int g = 0; g < 30; ++g) {
    generations.push_back(g);
    best.push_back(100.0 + 10.0 * std::sqrt(g));
    mean.push_back(g == 7 ? std::numeric_limits<double>::quiet_NaN() : 80.0 + 8.0 * std::sqrt(g));
  }
  fa::line_plot("GA fitness", "generation", "fitness", generations, {{"best", best}, {"mean", mean}},
                path("fitness.png"), path("fitness.svg"));
  expect_png(path("fitness.png"), 1000, 600);
  expect_svg(path("fitness.svg"));
  // A single generation (a degenerate x range) still draws.
  fa::line_plot("One generation", "generation", "fitness", {0.0}, {{"best", {5.0}}}, path("one.png"));
  expect_png(path("one.png"), 1000, 600);
}

// The stroke colours an SVG uses (cairo writes them as stroke:rgb(...)).
std::set<std::string> stroke_colours(const std::string& svg) {
  std::set<std::string> colours;
  for (auto at = svg.find("stroke:rgb("); at != std::string::npos; at = svg.find("stroke:rgb(", at + 1))
    colours.insert(svg.substr(at, svg.find(')', at) - at));
  return colours;
}

TEST_F(AnalysisPlots, AGuideIsGreyAndLeavesTheDataTheirColours) {
  const std::vector<double> x = {12, 24, 48, 96};
  const fa::Series data{"CPFA_u/uniform", {0.99, 1.0, 1.02, 1.09}};
  const fa::Series guide{"+10%", {1.1, 1.1, 1.1, 1.1}, {}, {}, true};
  fa::line_plot("data", "robots", "ratio", x, {data}, "", path("data.svg"));
  fa::line_plot("guided", "robots", "ratio", x, {guide, data}, "", path("guided.svg"));
  const auto alone = stroke_colours(read_bytes(path("data.svg")));
  const auto guided = stroke_colours(read_bytes(path("guided.svg")));
  for (const auto& colour : alone) EXPECT_TRUE(guided.count(colour)) << colour << ": the data line changed colour";
  std::vector<std::string> added;
  std::set_difference(guided.begin(), guided.end(), alone.begin(), alone.end(), std::back_inserter(added));
  ASSERT_EQ(added.size(), 1u) << "one colour, the guide's";
  const auto grey = added.front().substr(std::string("stroke:rgb(").size());
  const auto first = grey.substr(0, grey.find(','));
  EXPECT_EQ(grey, first + "," + first + "," + first) << "the guide is grey: " << added.front();
}

TEST_F(AnalysisPlots, GroupedBarPlotWritesPng) {
  fa::grouped_bar_plot("Share of CPFA_u choices", "share", {"uniform", "clustered", "powerlaw"},
                       {{"ADMA CPFA_u choices", {0.8, 0.1, std::numeric_limits<double>::quiet_NaN()}},
                        {"isolated resources", {1.0, 0.0, 0.25}}},
                       path("share.png"), path("share.svg"));
  expect_png(path("share.png"), 1000, 600);
  expect_svg(path("share.svg"));
}

TEST_F(AnalysisPlots, BadInputIsRefusedBeforeWriting) {
  EXPECT_THROW(fa::box_plot("t", "y", {}, path("a.png"), ""), std::invalid_argument);
  EXPECT_THROW(fa::box_plot("t", "y", {{"g", {1.0, std::nan("")}}}, path("a.png"), ""), std::invalid_argument);
  EXPECT_THROW(fa::box_plot("t", "y", sample_groups(), path("a.png"), "", {10, 10}), std::invalid_argument);
  EXPECT_THROW(fa::line_plot("t", "x", "y", {0, 1, 2}, {{"s", {1, 2}}}, path("a.png")), std::invalid_argument);
  EXPECT_THROW(fa::line_plot("t", "x", "y", {}, {{"s", {}}}, path("a.png")), std::invalid_argument);
  EXPECT_THROW(fa::line_plot("t", "x", "y", {0, 1}, {}, path("a.png")), std::invalid_argument);
  EXPECT_THROW(fa::grouped_bar_plot("t", "y", {"a", "b"}, {{"s", {0.5, 1.5}}}, path("a.png")),
               std::invalid_argument);
  EXPECT_THROW(fa::grouped_bar_plot("t", "y", {"a", "b"}, {{"s", {0.5}}}, path("a.png")), std::invalid_argument);
  EXPECT_TRUE(entries().empty());
}

TEST_F(AnalysisPlots, MissingDirectoryThrowsNamingThePath) {
  const std::string target = path("no/such/dir/box.png");
  try {
    fa::box_plot("t", "y", sample_groups(), target, "");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(target), std::string::npos) << error.what();
  }
  EXPECT_TRUE(entries().empty());
}

TEST_F(AnalysisPlots, FailedRenameLeavesNoTemporaryFile) {
  // The target is a non-empty directory: the temporary file is created beside
  // it, but renaming over a directory fails (even for root, which a
  // permission-based test would not stop), and the temporary must be removed.
  const std::string target = path("box.png");
  fs::create_directories(target);
  { std::ofstream(target + "/keep") << "x"; }
  for (int kind = 0; kind < 3; ++kind) {
    try {
      if (kind == 0) fa::box_plot("t", "y", sample_groups(), target, "");
      if (kind == 1) fa::line_plot("t", "x", "y", {0, 1}, {{"s", {1, 2}}}, target);
      if (kind == 2) fa::grouped_bar_plot("t", "y", {"a"}, {{"s", {0.5}}}, "", target);
      FAIL() << "expected std::runtime_error for plot kind " << kind;
    } catch (const std::runtime_error& error) {
      EXPECT_NE(std::string(error.what()).find(target), std::string::npos) << error.what();
    }
    ASSERT_EQ(entries(), std::vector<std::string>{"box.png"}) << "a temporary file was left behind";
    EXPECT_TRUE(fs::is_directory(target));
  }
}

TEST(AnalysisNiceTicks, RoundStepsCoveringTheRange) {
  const std::vector<std::pair<double, double>> ranges = {
      {0, 1}, {282, 1048}, {-3.7, 12.2}, {0.0012, 0.0049}, {99999, 100001}, {-5e6, -1e6}, {0, 57600}};
  for (const auto& [low, high] : ranges) {
    const std::vector<double> ticks = fa::nice_ticks(low, high, 6);
    ASSERT_GE(ticks.size(), 3u) << low << " " << high;
    EXPECT_LE(ticks.size(), 12u) << low << " " << high;
    const double step = ticks[1] - ticks[0];
    EXPECT_LE(ticks.front(), low + step * 1e-6);
    EXPECT_GE(ticks.back(), high - step * 1e-6);
    // The step is 1, 2 or 5 times a power of ten, and the ticks are its multiples.
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    EXPECT_TRUE(std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 || std::abs(mantissa - 5) < 1e-6)
        << "step " << step;
    for (const double tick : ticks) {
      EXPECT_NEAR(tick / step, std::round(tick / step), 1e-6) << tick;
    }
  }
  const std::vector<double> unit = fa::nice_ticks(0, 1, 6);
  ASSERT_EQ(unit.size(), 6u);
  for (std::size_t i = 0; i < unit.size(); ++i) EXPECT_NEAR(unit[i], 0.2 * static_cast<double>(i), 1e-12);
  // A single value still gives an axis around it.
  const std::vector<double> around = fa::nice_ticks(5, 5, 6);
  EXPECT_LT(around.front(), 5.0);
  EXPECT_GT(around.back(), 5.0);
  EXPECT_THROW(fa::nice_ticks(0, std::numeric_limits<double>::infinity(), 6), std::invalid_argument);
}
