#pragma once
// Replay files: one recorded run, to watch in the browser viewer (`forage
// view`) or to check against. The recorder drives an ordinary World and only
// reads it between steps, so the recorded run is exactly the unrecorded one.
//
// File layout (little-endian; docs/replay-format.md is the full reference):
//   "FORAGERP"  u32 format version  u32 header bytes  header (JSON, UTF-8)
//   placements  u32 count, each: u32 tick, u32 n, n x (f32 x, f32 y)
//   events      u32 count, each: u32 tick, u32 robot, i32 resource (>= 0: pickup
//               of that resource of the last placement at or before the
//               event's tick; -1: delivery)
//   frames      u32 count, each: u32 tick, u32 delivered, u32 pheromones P,
//               robots x (u16 x, u16 y, u16 heading, u8 state, u8 strategy),
//               P x (u16 x, u16 y, u16 weight)
//   "FORAGEND"
// Positions are quantised over the arena side (65535 steps), headings over
// a full turn, pheromone weights over [0, 1].
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/scenario.hpp"
#include "sim/shown_state.hpp"
#include "sim/strategy.hpp"
#include "sim/trial.hpp"
#include "sim/world.hpp"

namespace forage::sim {

// Version 2 adds the checksum before the end marker; version 1 files (no
// checksum) are still read.
constexpr std::uint32_t kReplayFormatVersion = 2;

struct ReplayPlacement {
  std::int64_t tick = 0;  // 0, then every jumble re-placement
  std::vector<float> x, y;
};

struct ReplayEvent {
  std::int64_t tick = 0;
  int robot = 0;
  int resource = -1;  // pickup: index into the last placement at or before `tick`; -1: delivery
  bool pickup() const { return resource >= 0; }
};

struct ReplayRobot {
  double x = 0, y = 0, heading = 0;  // metres, radians (dequantised)
  ShownState state = ShownState::travelling;
  StrategyChoice strategy = StrategyChoice::uniform;
};

struct ReplayPheromone {
  double x = 0, y = 0, weight = 0;
};

struct ReplayFrame {
  std::int64_t tick = 0;
  int delivered = 0;
  std::vector<ReplayRobot> robots;
  std::vector<ReplayPheromone> pheromones;
};

struct Replay {
  nlohmann::json header;
  std::vector<ReplayPlacement> placements;
  std::vector<ReplayEvent> events;
  std::vector<ReplayFrame> frames;
};

// A recorded run, before it is written out.
struct Recording {
  RunResult result;     // the run's result, exactly as run_trial gives it
  nlohmann::json header;  // what the recorder knows: format, the world's sizes and clock, frame spacing, counts
  std::string body;     // placements, events and frames, encoded
  std::int64_t frames = 0;
};

// Runs one trial with `seed` (the World seed: evaluate's trial k uses
// derive_seed(base, k)) and records a frame every `every_ticks` ticks of the
// world's clock (and the last tick).
Recording record_replay(const Scenario& scenario, const Strategy& strategy, Distribution distribution,
                        std::uint64_t seed, int every_ticks);

// The replay file's bytes: the recording's header with `description`
// (provenance, the run's row; forage record adds them) merged in, then the body.
std::string replay_file(const Recording& recording, const nlohmann::json& description);

// Parses a replay file's bytes; throws InputError naming `where` and what is
// wrong (bad magic, unknown version, truncated).
Replay parse_replay(const std::string& bytes, const std::string& where);
Replay read_replay(const std::string& path);

// Quantisation shared by the writer, the reader and the viewer.
std::uint16_t quantise_position(double value, double half_size);
double dequantise_position(std::uint16_t value, double half_size);

}  // namespace forage::sim
