// The browser viewer in a real browser: `forage record` then `forage view`,
// then Debian's chromium (headless, driven by tests/viewer/viewer_test.js
// with playwright-core from tests/viewer/package-lock.json) loads the page,
// seeks, and checks what is drawn and shown against this replay as read here.
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "sim/replay.hpp"

namespace forage::sim {
namespace {

namespace fs = std::filesystem;

const fs::path kDriver = fs::path(FORAGE_SOURCE_DIR) / "tests/viewer";

struct Output {
  int status = -1;
  std::string text;
};

Output run(const std::string& command, const fs::path& log) {
  const int raw = std::system((command + " > " + log.string() + " 2>&1").c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_whole_file(log.string())};
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("forage_viewer_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

const char* state_name(ShownState state) {
  static const char* names[] = {"searching", "travelling", "returning", "carrying"};
  return names[static_cast<int>(state)];
}

// Resources lying in the arena at `tick`, from the placements and pickups.
int resources_left(const Replay& replay, std::int64_t tick) {
  std::size_t shown = 0;
  while (shown + 1 < replay.placements.size() && replay.placements[shown + 1].tick <= tick) ++shown;
  int left = static_cast<int>(replay.placements[shown].x.size());
  for (const ReplayEvent& event : replay.events) {
    if (!event.pickup() || event.tick > tick) continue;
    std::size_t placement = 0;
    while (placement + 1 < replay.placements.size() && replay.placements[placement + 1].tick <= event.tick) ++placement;
    if (placement == shown) --left;
  }
  return left;
}

// What the page must show at a few frames, straight from the replay.
nlohmann::json expectations(const Replay& replay, bool adma) {
  const auto& world = replay.header["world"];
  const int every = replay.header["frame_every_ticks"];
  const int tps = world["ticks_per_second"];
  nlohmann::json expect = {{"frames", replay.frames.size()},
                           {"last_tick", replay.frames.back().tick},
                           {"frame_every_ticks", every},
                           {"duration_ticks", world["duration"].get<double>() * tps},
                           {"robots", world["robots"]},
                           {"robot_radius", world["robot_radius"]},
                           {"adma", adma}};
  const std::size_t last = replay.frames.size() - 1;
  for (const std::size_t index : {std::size_t{0}, std::size_t{3}, last / 4, last / 2, last}) {
    const ReplayFrame& frame = replay.frames[index];
    nlohmann::json robots = nlohmann::json::array();
    for (const ReplayRobot& robot : frame.robots)
      robots.push_back({{"x", robot.x}, {"y", robot.y}, {"heading", robot.heading},
                        {"state", state_name(robot.state)}, {"strategy", static_cast<int>(robot.strategy)}});
    expect["checks"].push_back({{"tick", frame.tick},
                                {"seconds", static_cast<double>(frame.tick) / tps},
                                {"delivered", frame.delivered},
                                {"pheromones", frame.pheromones.size()},
                                {"left", resources_left(replay, frame.tick)},
                                {"robots", robots}});
  }
  return expect;
}

void drive_browser(const std::string& record_arguments, bool adma, const std::string& name) {
  ASSERT_TRUE(fs::exists("/usr/bin/chromium")) << "chromium is missing: bash tools/setup.sh installs it";
  ASSERT_TRUE(fs::exists(kDriver / "node_modules/playwright-core"))
      << "playwright-core is missing: bash tools/setup.sh runs npm ci in tests/viewer";
  const fs::path dir = scratch(name);
  const std::string forage = FORAGE_BINARY;
  auto out = run(forage + " record " + record_arguments + " --out " + (dir / "run.replay").string(), dir / "record.log");
  ASSERT_EQ(out.status, 0) << out.text;
  out = run(forage + " view " + (dir / "run.replay").string() + " --out " + (dir / "run.html").string(), dir / "view.log");
  ASSERT_EQ(out.status, 0) << out.text;
  const std::string page = read_whole_file((dir / "run.html").string());
  EXPECT_EQ(page.find("http://"), std::string::npos) << "the page must not refer to the network";
  EXPECT_EQ(page.find("https://"), std::string::npos) << "the page must not refer to the network";

  const Replay replay = read_replay((dir / "run.replay").string());
  write_file_atomically((dir / "expect.json").string(), expectations(replay, adma).dump());
  out = run("node " + (kDriver / "viewer_test.js").string() + " --html " + (dir / "run.html").string() + " --expect " +
                (dir / "expect.json").string() + " --screenshot " + (dir / "screenshot.png").string(),
            dir / "browser.log");
  EXPECT_EQ(out.status, 0) << out.text;
  EXPECT_NE(out.text.find(" 0 failed"), std::string::npos) << out.text;
  const auto info = out.text.find("info ");
  if (info != std::string::npos) std::cout << out.text.substr(info, out.text.find('\n', info) - info) << "\n";
  const std::string png = read_whole_file((dir / "screenshot.png").string());
  EXPECT_EQ(png.substr(1, 3), "PNG");

  // The README's way to a still: chromium's own --screenshot, opened at a moment.
  const fs::path still = dir / "viewer.png";
  out = run("/usr/bin/chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
            " --disable-background-networking --disable-component-update --disable-sync --user-data-dir=" +
                (dir / "profile").string() + " --window-size=1280,900 --screenshot=" + still.string() + " \"file://" +
                (dir / "run.html").string() + "#t=120\"",
            dir / "chromium.log");
  EXPECT_EQ(out.status, 0) << out.text;
  ASSERT_TRUE(fs::exists(still)) << out.text;
  EXPECT_EQ(read_whole_file(still.string()).substr(1, 3), "PNG");
}

// The README's example run (forage record adma -d clustered --seed 3 ...).
TEST(Viewer, DefaultAdmaRunInChromium) {
  const std::string readme = read_whole_file(std::string(FORAGE_SOURCE_DIR) + "/README.md");
  EXPECT_NE(readme.find("forage record adma -d clustered --seed 3 --out run.replay"), std::string::npos);
  EXPECT_NE(readme.find("forage view run.replay --out run.html"), std::string::npos);
  drive_browser("adma -d clustered --seed 3", true, "default");
}

// 1,000 robots over a 200 m arena. CPFA robots first drive to the nest centre
// (docs/model.md), so from the default tight start grid they would only jam
// there; started 4 m apart they cross the arena towards it, which gives the
// page a spread-out swarm to draw and lone robots whose colour can be checked.
TEST(Viewer, ThousandRobotsInChromium) {
  drive_browser("CPFA_u -d uniform --seed 2 --set robots=1000 --set start_columns=39 --set start_rows=26"
                " --set start_spacing=4 --set arena_size=200 --set resources=20000 --set duration=300",
                false, "thousand");
}

}  // namespace
}  // namespace forage::sim
