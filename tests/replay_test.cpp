// Replay files: recording changes no result, frames and events agree with the
// run, jumble re-placements are kept, damaged files are refused, and
// `forage record` records exactly evaluate's trial.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/build_info.hpp"
#include "core/input_error.hpp"
#include "core/random.hpp"
#include "sim/replay.hpp"
#include "sim/strategy.hpp"
#include "sim/trial.hpp"
#include "sim/world.hpp"
#include "tests/support/run_result_equality.hpp"

namespace forage::sim {
namespace {

namespace fs = std::filesystem;

Strategy shipped(const std::string& name) {
  return load_strategy(std::string(FORAGE_SOURCE_DIR) + "/params/" + name + ".yaml").strategy;
}

Scenario short_scenario(double duration = 600) {
  Scenario scenario;
  scenario.duration = duration;
  return scenario;
}

using test_support::expect_same_result;

std::string bytes_of(const Recording& recording) { return replay_file(recording, {}); }

TEST(Replay, RecordingChangesNoResult) {
  for (const std::string name : {"CPFA_c", "adma", "ddsa"}) {
    for (const Distribution distribution : {Distribution::clustered, Distribution::jumble}) {
      SCOPED_TRACE(name + " on " + distribution_name(distribution));
      Scenario scenario = short_scenario(900);
      scenario.jumble_period = 300;
      const Strategy strategy = shipped(name);
      const auto recording = record_replay(scenario, strategy, distribution, 42, 16);
      expect_same_result(recording.result, run_trial(scenario, strategy, distribution, 42));
      EXPECT_GT(recording.result.resources_delivered, 0);
    }
  }
}

// Every frame against a World stepped to the same tick, in the world's own
// clock (DDSA's is 32 ticks per second).
void expect_frames_match_the_run(const std::string& name, int every_ticks) {
  SCOPED_TRACE(name);
  const Scenario scenario = short_scenario(400);
  const Strategy strategy = shipped(name);
  const auto replay = parse_replay(bytes_of(record_replay(scenario, strategy, Distribution::clustered, 9, every_ticks)), "test");
  World world(scenario, strategy, Distribution::clustered, 9);
  const std::int64_t total = world.scenario().total_ticks();
  ASSERT_EQ(replay.frames.size(), std::size_t(total / every_ticks + 1));
  EXPECT_EQ(replay.frames.back().tick, total);
  EXPECT_EQ(replay.header["world"]["ticks_per_second"], world.scenario().ticks_per_second);
  const double tolerance = scenario.arena_size / 65535.0;
  std::set<int> strategies_seen, states_seen;
  for (const ReplayFrame& frame : replay.frames) {
    world.run_until(frame.tick);
    ASSERT_EQ(world.tick(), frame.tick);
    ASSERT_EQ(frame.robots.size(), std::size_t(scenario.robots));
    EXPECT_EQ(frame.delivered, world.resources_delivered());
    EXPECT_EQ(frame.pheromones.size(), std::size_t(world.pheromones().active()));
    for (int robot = 0; robot < scenario.robots; ++robot) {
      const ReplayRobot& sample = frame.robots[std::size_t(robot)];
      EXPECT_NEAR(sample.x, world.robot_x(robot), tolerance);
      EXPECT_NEAR(sample.y, world.robot_y(robot), tolerance);
      EXPECT_NEAR(std::remainder(sample.heading - world.robot_heading(robot), 2 * M_PI), 0.0, 1e-4);
      EXPECT_EQ(sample.state, shown_state(world.robot_activity(robot), world.robot_carrying(robot)));
      EXPECT_EQ(sample.strategy, world.robot_strategy(robot));
      states_seen.insert(int(sample.state));
      strategies_seen.insert(int(sample.strategy));
    }
    for (std::size_t p = 0; p < frame.pheromones.size(); ++p) {
      const Pheromone& pheromone = world.pheromones().pheromones()[p];
      EXPECT_NEAR(frame.pheromones[p].weight, PheromoneBoard::weight(pheromone, world.time()), 1.0 / 65535);
    }
  }
  for (const ShownState state : {ShownState::searching, ShownState::travelling, ShownState::carrying})
    EXPECT_TRUE(states_seen.count(int(state))) << "a run this long shows state " << int(state);
  if (name == "adma")
    EXPECT_EQ(strategies_seen.size(), 2u) << "ADMA robots use both strategies";
  else
    EXPECT_EQ(strategies_seen, std::set<int>{int(StrategyChoice::uniform)});
}

TEST(Replay, FramesMatchTheRun) {
  expect_frames_match_the_run("adma", 32);
  expect_frames_match_the_run("ddsa", 64);
}

// The activities of sim::Activity fold into the four shown states, a carried
// resource first.
TEST(Replay, ShownStates) {
  for (const Activity activity :
       {Activity::departing, Activity::searching, Activity::surveying, Activity::returning, Activity::idle})
    EXPECT_EQ(shown_state(activity, true), ShownState::carrying);
  EXPECT_EQ(shown_state(Activity::searching, false), ShownState::searching);
  EXPECT_EQ(shown_state(Activity::surveying, false), ShownState::searching);
  EXPECT_EQ(shown_state(Activity::returning, false), ShownState::returning);
  EXPECT_EQ(shown_state(Activity::departing, false), ShownState::travelling);
  EXPECT_EQ(shown_state(Activity::idle, false), ShownState::travelling);
}

// Frames at every tick: each pickup's resource lies in reach of its robot,
// each delivery happens at the nest, and the running count follows the events.
TEST(Replay, EventsAgreeWithTheFrames) {
  Scenario scenario = short_scenario(500);
  scenario.jumble_period = 150;
  const auto recording = record_replay(scenario, shipped("CPFA_c"), Distribution::jumble, 5, 1);
  const auto replay = parse_replay(bytes_of(recording), "test");
  ASSERT_EQ(replay.frames.size(), std::size_t(scenario.total_ticks() + 1));
  EXPECT_EQ(replay.placements.size(), 1u + 500 / 150);
  int deliveries = 0;
  std::map<std::int64_t, int> delivered_by_tick;
  std::set<std::pair<std::size_t, int>> picked;
  for (const ReplayEvent& event : replay.events) {
    const ReplayRobot& robot = replay.frames[std::size_t(event.tick)].robots[std::size_t(event.robot)];
    if (event.pickup()) {
      // The last placement at or before the pickup's tick (a re-placement
      // comes before the controllers' pickups in a tick).
      std::size_t placement = 0;
      while (placement + 1 < replay.placements.size() && replay.placements[placement + 1].tick <= event.tick) ++placement;
      const auto& layout = replay.placements[placement];
      ASSERT_LT(std::size_t(event.resource), layout.x.size());
      EXPECT_LE(std::hypot(layout.x[std::size_t(event.resource)] - robot.x, layout.y[std::size_t(event.resource)] - robot.y),
                scenario.pickup_range + 1e-3);
      EXPECT_TRUE(picked.insert({placement, event.resource}).second) << "a resource picked up twice";
      EXPECT_EQ(robot.state, ShownState::carrying);
    } else {
      EXPECT_LT(std::hypot(robot.x, robot.y), scenario.nest_radius + 1e-3);
      ++deliveries;
    }
    delivered_by_tick[event.tick] = deliveries;
  }
  EXPECT_EQ(deliveries, recording.result.resources_delivered);
  EXPECT_GT(deliveries, 0);
  int running = 0;
  for (const ReplayFrame& frame : replay.frames) {
    if (delivered_by_tick.count(frame.tick)) running = delivered_by_tick[frame.tick];
    ASSERT_EQ(frame.delivered, running) << "at tick " << frame.tick;
  }
}

TEST(Replay, DefaultHourIsAFewMegabytes) {
  const auto recording = record_replay(Scenario{}, shipped("adma"), Distribution::clustered, 1, 16);
  EXPECT_EQ(recording.frames, Scenario{}.total_ticks() / 16 + 1);
  EXPECT_LT(bytes_of(recording).size(), 4u << 20);
}

TEST(Replay, HeaderDescribesTheRun) {
  const Scenario scenario = short_scenario(120);
  const auto recording = record_replay(scenario, shipped("ddsa"), Distribution::uniform, 77, 32);
  const auto header = parse_replay(replay_file(recording, {{"base_seed", 3}, {"run", {{"trial", 2}}}}), "test").header;
  EXPECT_EQ(header["format_version"], kReplayFormatVersion);
  EXPECT_EQ(header["base_seed"], 3);
  EXPECT_EQ(header["run"]["trial"], 2);
  EXPECT_EQ(header["world"]["robots"], scenario.robots);
  EXPECT_EQ(header["world"]["duration"], 120);
  // The run's clock: DDSA's own, not the scenario's.
  EXPECT_EQ(header["world"]["ticks_per_second"], effective_scenario(scenario, shipped("ddsa")).ticks_per_second);
  EXPECT_NE(header["world"]["ticks_per_second"], scenario.ticks_per_second);
  EXPECT_EQ(header["frame_every_ticks"], 32);
  EXPECT_EQ(header["frames"], recording.frames);
}

void expect_refused(const std::string& bytes, const std::string& words) {
  try {
    parse_replay(bytes, "damaged.replay");
    ADD_FAILURE() << "accepted a damaged replay (" << words << ")";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("damaged.replay"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find(words), std::string::npos) << error.what();
  }
}

TEST(Replay, DamagedFilesAreRefused) {
  const std::string bytes = bytes_of(record_replay(short_scenario(60), shipped("CPFA_u"), Distribution::uniform, 1, 16));
  expect_refused(bytes.substr(0, bytes.size() / 2), "truncated");
  expect_refused(bytes.substr(0, bytes.size() - 3), "truncated");
  expect_refused("NOTAREPLAY" + bytes.substr(10), "FORAGERP");
  std::string future = bytes;
  future[8] = 9;
  expect_refused(future, "format version 9");
  expect_refused(bytes + "x", "after the end marker");
}

// Issue 32, group 5: every header key a reader relies on is checked, with
// its name, and a byte changed anywhere is refused by the checksum.
TEST(Replay, TheHeaderIsCheckedKeyByKeyAndEveryByteByTheChecksum) {
  const Recording recording = record_replay(short_scenario(60), shipped("CPFA_u"), Distribution::uniform, 1, 16);
  const nlohmann::json world = recording.header["world"];
  const auto with_world = [&](const std::string& key, const nlohmann::json& value) {
    nlohmann::json changed = world;
    changed[key] = value;
    return replay_file(recording, {{"world", changed}});
  };
  expect_refused(with_world("arena_size", "thirty"), "header key 'world.arena_size'");
  expect_refused(with_world("arena_size", -8.0), "header key 'world.arena_size'");
  expect_refused(with_world("duration", std::numeric_limits<double>::infinity()), "header key 'world.duration'");
  expect_refused(with_world("robots", 2.5), "header key 'world.robots'");
  expect_refused(with_world("robots", 0), "header key 'world.robots'");
  expect_refused(replay_file(recording, {{"format_version", 99}}), "header key 'format_version'");
  expect_refused(replay_file(recording, {{"frames", 3}}), "frame count");
  expect_refused(replay_file(recording, {{"format", "something else"}}), "header key 'format'");
  std::string future = replay_file(recording, {});
  future[8] = 99;
  expect_refused(future, "format version 99");
  // Every 97th byte after the header changed: each is refused.
  const std::string bytes = replay_file(recording, {});
  const std::size_t body = 16 + recording.header.dump().size();
  int tried = 0;
  for (std::size_t at = body; at + 8 < bytes.size(); at += 97, ++tried) {
    std::string damaged = bytes;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x21);
    EXPECT_THROW(parse_replay(damaged, "damaged.replay"), InputError) << "byte " << at << " of " << bytes.size();
  }
  EXPECT_GT(tried, 20);
}

// A version 1 file (no checksum) is still read.
TEST(Replay, AVersionOneFileIsStillRead) {
  const Recording recording = record_replay(short_scenario(60), shipped("CPFA_u"), Distribution::uniform, 1, 16);
  std::string bytes = replay_file(recording, {{"format_version", 1}});
  bytes[8] = 1;
  bytes.erase(bytes.size() - 24, 16);  // the checksum
  const Replay replay = parse_replay(bytes, "old.replay");
  EXPECT_EQ(replay.frames.size(), static_cast<std::size_t>(recording.frames));
}

// --- through the forage binary ---

struct Output {
  int status = -1;
  std::string out;   // standard output
  std::string text;  // standard output and error
};

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / ("forage_replay_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

Output forage(const std::string& arguments) {
  const fs::path out = scratch() / "stdout.log", err = scratch() / "stderr.log";
  const int raw = std::system(
      (std::string(FORAGE_BINARY) + " " + arguments + " > " + out.string() + " 2> " + err.string()).c_str());
  const std::string standard_output = read_whole_file(out.string());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, standard_output, standard_output + read_whole_file(err.string())};
}

// `forage record --trial 1` is row 1 of `forage evaluate --trials 2 --json`:
// every per-run field (deliveries by minute included), for a CPFA-based and
// the DDSA swarm (which runs on its own clock), and the same provenance.
void expect_record_equals_evaluate(const std::string& strategy, const std::string& settings, double every) {
  SCOPED_TRACE(strategy);
  const fs::path replay_path = scratch() / (strategy + ".replay");
  const auto record = forage("record " + strategy + settings + " --trial 1 --every " + std::to_string(every) +
                             " --out " + replay_path.string());
  ASSERT_EQ(record.status, 0) << record.text;
  const auto evaluate = forage("evaluate " + strategy + settings + " --trials 2 --json");
  ASSERT_EQ(evaluate.status, 0) << evaluate.text;
  const auto evaluation = nlohmann::json::parse(evaluate.out);
  const auto replay = read_replay(replay_path.string());
  const auto& header = replay.header;

  nlohmann::json run = header["run"];
  EXPECT_EQ(run["delivery_hash"].get<std::string>().size(), 16u);
  run.erase("delivery_hash");  // not one of evaluate's columns
  EXPECT_EQ(run, evaluation["evaluations"][0]["runs"][1]);
  EXPECT_EQ(run["seed"], derive_seed(7, 1));
  EXPECT_EQ(run["trial"], 1);
  EXPECT_EQ(header["base_seed"], 7);
  EXPECT_EQ(replay.frames.back().delivered, run["delivered"].get<int>());

  const auto& provenance = header["provenance"];
  EXPECT_EQ(provenance["forage_version"], forage_version());
  EXPECT_EQ(provenance["forage_commit"], forage_commit());
  EXPECT_EQ(provenance["strategies"], evaluation["provenance"]["strategies"]);
  EXPECT_EQ(provenance["scenario"], evaluation["provenance"]["scenario"]);
  EXPECT_EQ(provenance["overrides"], evaluation["provenance"]["overrides"]);
  EXPECT_NE(provenance["command"].get<std::string>().find("record " + strategy), std::string::npos);

  // Frames every `every` seconds of the run's own clock, to its end.
  const int ticks_per_second = header["world"]["ticks_per_second"];
  const double duration = header["world"]["duration"];
  EXPECT_EQ(header["frame_every_ticks"], std::lround(every * ticks_per_second));
  EXPECT_EQ(replay.frames.back().tick, std::llround(duration * ticks_per_second));
  EXPECT_EQ(replay.frames.size(), std::size_t(std::llround(duration / every)) + 1);
}

TEST(RecordCommand, RecordsEvaluatesTrial) {
  expect_record_equals_evaluate("adma", " -d clustered --seed 7 --set duration=600", 1.0);
  expect_record_equals_evaluate("ddsa", " -d clustered --seed 7 --set duration=600", 0.5);
}

TEST(RecordCommand, RefusesBadInputAndWritesNothing) {
  const fs::path out = scratch() / "refused.replay";
  fs::remove(out);
  auto result = forage("record CPFA_u -d uniform --every 0.01 --out " + out.string());
  EXPECT_EQ(result.status, 2) << result.text;
  EXPECT_NE(result.text.find("--every"), std::string::npos) << result.text;
  // One tick of DDSA's clock (32 per second) is half a tick of CPFA's (16).
  result = forage("record CPFA_u -d uniform --every 0.03125 --out " + out.string());
  EXPECT_EQ(result.status, 2) << result.text;
  result = forage("record CPFA_u -d uniform --out " + (scratch() / "no/such/dir/x.replay").string());
  EXPECT_EQ(result.status, 2) << result.text;
  result = forage("record CPFA_u -d sideways --out " + out.string());
  EXPECT_EQ(result.status, 2) << result.text;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace forage::sim
