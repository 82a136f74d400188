#include "sim/replay.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/input_error.hpp"

namespace forage::sim {

namespace {

static_assert(std::endian::native == std::endian::little, "replay files are little-endian");

constexpr char kMagic[] = "FORAGERP";
constexpr char kEndMagic[] = "FORAGEND";
constexpr double kTwoPi = 2.0 * std::numbers::pi;

class ByteWriter {
 public:
  explicit ByteWriter(std::string& out) : out_(out) {}
  template <typename T>
  void put(T value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out_.append(bytes, sizeof(T));
  }
  void put_text(const char* text, std::size_t length) { out_.append(text, length); }

 private:
  std::string& out_;
};

class ByteReader {
 public:
  ByteReader(const std::string& bytes, const std::string& where) : bytes_(bytes), where_(where) {}
  template <typename T>
  T get(const char* what) {
    need(sizeof(T), what);
    T value;
    std::memcpy(&value, bytes_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
    return value;
  }
  std::string get_text(std::size_t length, const char* what) {
    need(length, what);
    std::string text = bytes_.substr(offset_, length);
    offset_ += length;
    return text;
  }
  // A count of records of `record_bytes` each that must fit in what is left.
  std::uint32_t get_count(std::size_t record_bytes, const char* what) {
    const auto count = get<std::uint32_t>(what);
    if (record_bytes > 0 && count > (bytes_.size() - offset_) / record_bytes) fail(fmt::format("truncated: the {} count {} exceeds the file", what, count));
    return count;
  }
  std::size_t left() const { return bytes_.size() - offset_; }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(fmt::format("{}: not a valid forage replay: {} (at byte {})", where_, what, offset_));
  }

 private:
  void need(std::size_t length, const char* what) const {
    if (length > bytes_.size() - offset_) fail(fmt::format("truncated in the {}", what));
  }
  const std::string& bytes_;
  const std::string& where_;
  std::size_t offset_ = 0;
};

std::uint16_t quantise_unit(double value) {
  return static_cast<std::uint16_t>(std::lround(std::clamp(value, 0.0, 1.0) * 65535.0));
}

std::uint16_t quantise_heading(double heading) {
  double turn = (heading + std::numbers::pi) / kTwoPi;
  turn -= std::floor(turn);
  return static_cast<std::uint16_t>(std::lround(turn * 65536.0) & 0xffff);
}

// Watches a World between steps and writes what it sees.
class Recorder {
 public:
  Recorder(const World& world, int every_ticks) : world_(world), every_ticks_(every_ticks) {
    carrying_.assign(static_cast<std::size_t>(world.robot_count()), 0);
  }

  void start() {
    add_placement();
    add_frame();
  }

  void after_step() {
    // A jumble re-placement (the loop phase) comes before the controllers'
    // pickups in a tick (docs/model.md, "The tick"), so a pickup in the same
    // tick refers to the new placement.
    if (world_.redistributions() != redistributions_) add_placement();
    for (int robot = 0; robot < world_.robot_count(); ++robot) {
      const auto i = static_cast<std::size_t>(robot);
      const bool carrying = world_.robot_carrying(robot);
      if (carrying == (carrying_[i] != 0)) continue;
      carrying_[i] = carrying ? 1 : 0;
      events_.push_back({world_.tick(), robot, carrying ? picked_resource(robot) : -1});
    }
    if (world_.tick() % every_ticks_ == 0 || world_.finished()) add_frame();
  }

  // Placements, events and frames, encoded.
  std::string body() const {
    std::string out;
    ByteWriter writer(out);
    writer.put<std::uint32_t>(static_cast<std::uint32_t>(placements_.size()));
    for (const ReplayPlacement& placement : placements_) {
      writer.put<std::uint32_t>(static_cast<std::uint32_t>(placement.tick));
      writer.put<std::uint32_t>(static_cast<std::uint32_t>(placement.x.size()));
      for (std::size_t r = 0; r < placement.x.size(); ++r) writer.put<float>(placement.x[r]), writer.put<float>(placement.y[r]);
    }
    writer.put<std::uint32_t>(static_cast<std::uint32_t>(events_.size()));
    for (const ReplayEvent& event : events_) {
      writer.put<std::uint32_t>(static_cast<std::uint32_t>(event.tick));
      writer.put<std::uint32_t>(static_cast<std::uint32_t>(event.robot));
      writer.put<std::int32_t>(event.resource);
    }
    writer.put<std::uint32_t>(static_cast<std::uint32_t>(frame_count_));
    out += frames_;
    return out;
  }

  std::int64_t frame_count() const { return frame_count_; }
  std::size_t placement_count() const { return placements_.size(); }
  std::size_t event_count() const { return events_.size(); }

 private:
  void add_placement() {
    redistributions_ = world_.redistributions();
    const ResourceField& field = world_.resources();
    ReplayPlacement placement;
    placement.tick = world_.tick();
    for (int r = 0; r < field.placed(); ++r) {
      placement.x.push_back(static_cast<float>(field.x(r)));
      placement.y.push_back(static_cast<float>(field.y(r)));
    }
    placements_.push_back(std::move(placement));
    index_placement(field);
  }

  // Resources by grid cell, to find which one a robot has just picked up.
  void index_placement(const ResourceField& field) {
    const double half = world_.scenario().half_size();
    cell_size_ = std::max(world_.scenario().pickup_range, 0.05);
    cells_per_side_ = std::max(1, static_cast<int>(std::ceil(2 * half / cell_size_)));
    cells_.assign(static_cast<std::size_t>(cells_per_side_) * static_cast<std::size_t>(cells_per_side_), {});
    taken_.assign(static_cast<std::size_t>(field.placed()), 0);
    for (int r = 0; r < field.placed(); ++r) cells_[cell_of(field.x(r), field.y(r))].push_back(r);
  }

  std::size_t cell_of(double x, double y) const {
    const double half = world_.scenario().half_size();
    const int column = std::clamp(static_cast<int>((x + half) / cell_size_), 0, cells_per_side_ - 1);
    const int row = std::clamp(static_cast<int>((y + half) / cell_size_), 0, cells_per_side_ - 1);
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(cells_per_side_) + static_cast<std::size_t>(column);
  }

  // The resource that vanished nearest the robot this tick (pickups are in
  // the control phase, after the physics moved it, so it is still where it
  // picked up).
  int picked_resource(int robot) {
    const ResourceField& field = world_.resources();
    const double x = world_.robot_x(robot), y = world_.robot_y(robot), half = world_.scenario().half_size();
    const int column = std::clamp(static_cast<int>((x + half) / cell_size_), 0, cells_per_side_ - 1);
    const int row = std::clamp(static_cast<int>((y + half) / cell_size_), 0, cells_per_side_ - 1);
    int best = -1;
    double best_distance = 1e300;
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        const int c = column + dc, r = row + dr;
        if (c < 0 || r < 0 || c >= cells_per_side_ || r >= cells_per_side_) continue;
        for (const int candidate : cells_[static_cast<std::size_t>(r * cells_per_side_ + c)]) {
          if (taken_[static_cast<std::size_t>(candidate)] || field.present(candidate)) continue;
          const double distance = std::hypot(field.x(candidate) - x, field.y(candidate) - y);
          if (distance < best_distance) best_distance = distance, best = candidate;
        }
      }
    if (best < 0) best = nearest_vanished(x, y);  // never expected; keeps the event a pickup
    if (best >= 0) taken_[static_cast<std::size_t>(best)] = 1;
    return best;
  }

  int nearest_vanished(double x, double y) const {
    const ResourceField& field = world_.resources();
    int best = -1;
    double best_distance = 1e300;
    for (int r = 0; r < field.placed(); ++r) {
      if (taken_[static_cast<std::size_t>(r)] || field.present(r)) continue;
      const double distance = std::hypot(field.x(r) - x, field.y(r) - y);
      if (distance < best_distance) best_distance = distance, best = r;
    }
    return best;
  }

  void add_frame() {
    ByteWriter writer(frames_);
    const double half = world_.scenario().half_size();
    const auto& pheromones = world_.pheromones().pheromones();
    writer.put<std::uint32_t>(static_cast<std::uint32_t>(world_.tick()));
    writer.put<std::uint32_t>(static_cast<std::uint32_t>(world_.resources_delivered()));
    writer.put<std::uint32_t>(static_cast<std::uint32_t>(pheromones.size()));
    for (int robot = 0; robot < world_.robot_count(); ++robot) {
      writer.put<std::uint16_t>(quantise_position(world_.robot_x(robot), half));
      writer.put<std::uint16_t>(quantise_position(world_.robot_y(robot), half));
      writer.put<std::uint16_t>(quantise_heading(world_.robot_heading(robot)));
      writer.put<std::uint8_t>(
          static_cast<std::uint8_t>(shown_state(world_.robot_activity(robot), world_.robot_carrying(robot))));
      writer.put<std::uint8_t>(static_cast<std::uint8_t>(world_.robot_strategy(robot)));
    }
    for (const Pheromone& pheromone : pheromones) {
      writer.put<std::uint16_t>(quantise_position(pheromone.x, half));
      writer.put<std::uint16_t>(quantise_position(pheromone.y, half));
      writer.put<std::uint16_t>(quantise_unit(PheromoneBoard::weight(pheromone, world_.time())));
    }
    ++frame_count_;
  }

  const World& world_;
  int every_ticks_;
  std::vector<std::uint8_t> carrying_;
  int redistributions_ = 0;
  std::vector<ReplayPlacement> placements_;
  std::vector<ReplayEvent> events_;
  std::string frames_;
  std::int64_t frame_count_ = 0;
  double cell_size_ = 1.0;
  int cells_per_side_ = 1;
  std::vector<std::vector<int>> cells_;
  std::vector<std::uint8_t> taken_;
};

// What a reader needs to draw the frames; the scenario's every setting is in
// the provenance forage record adds. The clock is the world's own (DDSA's
// 32 ticks per second).
nlohmann::json world_json(const Scenario& scenario) {
  return {{"ticks_per_second", scenario.ticks_per_second}, {"duration", scenario.duration},
          {"robots", scenario.robots},                     {"resources", scenario.resources},
          {"arena_size", scenario.arena_size},             {"nest_radius", scenario.nest_radius},
          {"robot_radius", scenario.robot_radius},         {"resource_radius", scenario.resource_radius}};
}

}  // namespace

std::uint16_t quantise_position(double value, double half_size) {
  return quantise_unit((value + half_size) / (2 * half_size));
}

double dequantise_position(std::uint16_t value, double half_size) {
  return value / 65535.0 * (2 * half_size) - half_size;
}

Recording record_replay(const Scenario& scenario, const Strategy& strategy, Distribution distribution,
                        std::uint64_t seed, int every_ticks) {
  World world(scenario, strategy, distribution, seed);
  every_ticks = std::max(1, every_ticks);
  Recorder recorder(world, every_ticks);
  recorder.start();
  Recording recording;
  recording.result = finish_trial(world, [&] { recorder.after_step(); });
  recording.header = {{"format", "forage replay"},
                      {"format_version", kReplayFormatVersion},
                      {"world", world_json(world.scenario())},
                      {"frame_every_ticks", every_ticks},
                      {"frames", recorder.frame_count()},
                      {"events", recorder.event_count()},
                      {"placements", recorder.placement_count()}};
  recording.body = recorder.body();
  recording.frames = recorder.frame_count();
  return recording;
}

std::string replay_file(const Recording& recording, const nlohmann::json& description) {
  nlohmann::json header = recording.header;
  if (description.is_object()) header.update(description);
  const std::string text = header.dump();
  std::string out;
  ByteWriter writer(out);
  writer.put_text(kMagic, 8);
  writer.put<std::uint32_t>(kReplayFormatVersion);
  writer.put<std::uint32_t>(static_cast<std::uint32_t>(text.size()));
  writer.put_text(text.data(), text.size());
  out += recording.body;
  const std::string checksum = content_hash(out).substr(std::string("xxh64:").size());  // 16 hex digits
  writer.put_text(checksum.data(), checksum.size());
  writer.put_text(kEndMagic, 8);
  return out;
}

namespace {

// The header's keys a reader relies on, checked one by one (a string where a
// number belongs, a negative arena, an infinite duration): InputError naming
// the key.
struct HeaderChecker {
  const nlohmann::json& header;
  const std::string& where;
  [[noreturn]] void fail(const std::string& key, const std::string& expected) const {
    throw InputError(fmt::format("{}: not a valid forage replay: header key '{}': expected {}", where, key, expected));
  }
  const nlohmann::json& at(const nlohmann::json& object, const std::string& key, const std::string& name) const {
    if (!object.is_object() || !object.contains(key)) fail(name, "it to be there");
    return object[key];
  }
  double number(const nlohmann::json& object, const std::string& key, const std::string& name, double low,
                double high) const {
    const auto& value = at(object, key, name);
    const std::string expected = fmt::format("a number from {} to {}", low, high);
    if (!value.is_number()) fail(name, expected);
    const double x = value.get<double>();
    if (!std::isfinite(x) || x < low || x > high) fail(name, expected);
    return x;
  }
  std::int64_t whole(const nlohmann::json& object, const std::string& key, const std::string& name, std::int64_t low,
                     std::int64_t high) const {
    const auto& value = at(object, key, name);
    const std::string expected = fmt::format("a whole number from {} to {}", low, high);
    if (!value.is_number_integer()) fail(name, expected);
    const auto x = value.get<std::int64_t>();
    if (x < low || x > high) fail(name, expected);
    return x;
  }
};

}  // namespace

Replay parse_replay(const std::string& bytes, const std::string& where) {
  ByteReader reader(bytes, where);
  if (reader.get_text(8, "magic") != kMagic) reader.fail("it does not start with FORAGERP");
  const auto version = reader.get<std::uint32_t>("format version");
  if (version != 1 && version != kReplayFormatVersion)
    reader.fail(fmt::format("format version {}, this forage reads versions 1 and {}", version, kReplayFormatVersion));
  Replay replay;
  const auto header_bytes = reader.get_count(1, "header");
  try {
    replay.header = nlohmann::json::parse(reader.get_text(header_bytes, "header"));
  } catch (const nlohmann::json::exception& error) {
    reader.fail(std::string("the header is not JSON: ") + error.what());
  }
  const HeaderChecker check{replay.header, where};
  if (!replay.header.is_object() || check.at(replay.header, "format", "format") != "forage replay")
    check.fail("format", "\"forage replay\"");
  if (check.whole(replay.header, "format_version", "format_version", 1, 99) != version)
    check.fail("format_version", fmt::format("{}, the version in the file's first bytes", version));
  const auto& world = check.at(replay.header, "world", "world");
  const int robots = static_cast<int>(check.whole(world, "robots", "world.robots", 1, 1000000));
  check.whole(world, "resources", "world.resources", 0, 100000000);
  const double ticks_per_second = check.number(world, "ticks_per_second", "world.ticks_per_second", 1e-3, 1e6);
  const double duration = check.number(world, "duration", "world.duration", 1e-3, 1e9);
  const double half = check.number(world, "arena_size", "world.arena_size", 1e-3, 1e7) / 2;
  for (const char* key : {"nest_radius", "robot_radius", "resource_radius"})
    check.number(world, key, std::string("world.") + key, 0, 2 * half);
  check.whole(replay.header, "frame_every_ticks", "frame_every_ticks", 1, 1LL << 32);
  const auto last_tick = static_cast<std::int64_t>(std::ceil(duration * ticks_per_second)) + 1;
  const auto counted = [&](const char* key) { return check.whole(replay.header, key, key, 0, 1LL << 32); };
  const std::int64_t frames_said = counted("frames"), events_said = counted("events"),
                     placements_said = counted("placements");
  const auto placements = reader.get_count(8, "placements");
  for (std::uint32_t p = 0; p < placements; ++p) {
    ReplayPlacement placement;
    placement.tick = reader.get<std::uint32_t>("placement");
    const auto count = reader.get_count(8, "placement");
    for (std::uint32_t r = 0; r < count; ++r) {
      placement.x.push_back(reader.get<float>("placement"));
      placement.y.push_back(reader.get<float>("placement"));
    }
    if (placement.tick > last_tick || (p > 0 && placement.tick < replay.placements.back().tick))
      reader.fail("a placement's tick is out of order or after the run's end");
    for (std::size_t r = 0; r < placement.x.size(); ++r)
      if (!(std::abs(placement.x[r]) <= half * 1.01) || !(std::abs(placement.y[r]) <= half * 1.01))
        reader.fail("a placed resource lies outside the arena");
    replay.placements.push_back(std::move(placement));
  }
  if (placements != placements_said) reader.fail("the placement count differs from the header's 'placements'");
  if (placements == 0 || replay.placements.front().tick != 0) reader.fail("no placement at tick 0");
  const auto events = reader.get_count(12, "events");
  for (std::uint32_t e = 0; e < events; ++e) {
    ReplayEvent event;
    event.tick = reader.get<std::uint32_t>("events");
    event.robot = static_cast<int>(reader.get<std::uint32_t>("events"));
    event.resource = reader.get<std::int32_t>("events");
    if (event.robot >= robots) reader.fail(fmt::format("an event names robot {} of {}", event.robot, robots));
    if (event.tick > last_tick || (e > 0 && event.tick < replay.events.back().tick))
      reader.fail("an event's tick is out of order or after the run's end");
    if (event.resource < -1) reader.fail("an event's resource is below -1");
    replay.events.push_back(event);
  }
  if (events != events_said) reader.fail("the event count differs from the header's 'events'");
  const auto frames = reader.get_count(12, "frames");
  for (std::uint32_t f = 0; f < frames; ++f) {
    ReplayFrame frame;
    frame.tick = reader.get<std::uint32_t>("frames");
    frame.delivered = static_cast<int>(reader.get<std::uint32_t>("frames"));
    if (frame.tick > last_tick || (f > 0 && (frame.tick < replay.frames.back().tick ||
                                             frame.delivered < replay.frames.back().delivered)))
      reader.fail("a frame's tick or delivered count is out of order, or after the run's end");
    const auto pheromones = reader.get<std::uint32_t>("frames");
    for (int robot = 0; robot < robots; ++robot) {
      ReplayRobot sample;
      sample.x = dequantise_position(reader.get<std::uint16_t>("frames"), half);
      sample.y = dequantise_position(reader.get<std::uint16_t>("frames"), half);
      sample.heading = reader.get<std::uint16_t>("frames") / 65536.0 * kTwoPi - std::numbers::pi;
      const auto state = reader.get<std::uint8_t>("frames");
      const auto strategy = reader.get<std::uint8_t>("frames");
      if (state >= kShownStates || strategy > 1) reader.fail("a robot state out of range");
      sample.state = static_cast<ShownState>(state);
      sample.strategy = static_cast<StrategyChoice>(strategy);
      frame.robots.push_back(sample);
    }
    if (pheromones > reader.left() / 6) reader.fail("truncated: the pheromone count exceeds the file");
    for (std::uint32_t p = 0; p < pheromones; ++p) {
      ReplayPheromone pheromone;
      pheromone.x = dequantise_position(reader.get<std::uint16_t>("frames"), half);
      pheromone.y = dequantise_position(reader.get<std::uint16_t>("frames"), half);
      pheromone.weight = reader.get<std::uint16_t>("frames") / 65535.0;
      frame.pheromones.push_back(pheromone);
    }
    replay.frames.push_back(std::move(frame));
  }
  if (frames != frames_said) reader.fail("the frame count differs from the header's 'frames'");
  if (version >= 2) reader.get_text(16, "checksum");  // checked above
  if (reader.get_text(8, "end marker") != kEndMagic) reader.fail("it does not end with FORAGEND");
  if (reader.left() != 0) reader.fail("bytes after the end marker");
  // Version 2: the checksum of every byte before it; a damaged byte that
  // still reads as a possible value is refused here.
  if (version >= 2) {
    constexpr std::size_t kChecksum = 16, kEnd = 8;
    const std::string recorded = bytes.substr(bytes.size() - kEnd - kChecksum, kChecksum);
    const std::string computed =
        content_hash(std::string_view(bytes).substr(0, bytes.size() - kEnd - kChecksum)).substr(6);
    if (recorded != computed)
      reader.fail(fmt::format("the checksum does not match (recorded {}, computed {}): the file was damaged or edited",
                              recorded, computed));
  }
  return replay;
}

Replay read_replay(const std::string& path) { return parse_replay(read_whole_file(path), path); }

}  // namespace forage::sim
