// read_replay(): a replay file (docs/replay-format.md) as numpy arrays, read by
// sim/replay's own reader, so Python scripts need no reader of their own.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "python/module.hpp"
#include "sim/replay.hpp"

namespace py = pybind11;

namespace forage::python {

namespace {

template <typename Value>
py::array_t<Value> column(const std::vector<Value>& values) {
  return py::array_t<Value>(static_cast<py::ssize_t>(values.size()), values.data());
}

// frames x robots, one value a robot a frame.
template <typename Value, typename Pick>
py::array_t<Value> per_robot(const sim::Replay& replay, Pick pick) {
  const auto frames = static_cast<py::ssize_t>(replay.frames.size());
  const auto robots = static_cast<py::ssize_t>(replay.frames.empty() ? 0 : replay.frames.front().robots.size());
  py::array_t<Value> array({frames, robots});
  auto view = array.template mutable_unchecked<2>();
  for (py::ssize_t frame = 0; frame < frames; ++frame)
    for (py::ssize_t robot = 0; robot < robots; ++robot)
      view(frame, robot) = pick(replay.frames[static_cast<std::size_t>(frame)].robots[static_cast<std::size_t>(robot)]);
  return array;
}

py::list placements(const sim::Replay& replay) {
  py::list list;
  for (const sim::ReplayPlacement& placement : replay.placements) {
    py::array_t<double> resources({static_cast<py::ssize_t>(placement.x.size()), py::ssize_t{2}});
    auto view = resources.mutable_unchecked<2>();
    for (py::ssize_t index = 0; index < view.shape(0); ++index) {
      view(index, 0) = placement.x[static_cast<std::size_t>(index)];
      view(index, 1) = placement.y[static_cast<std::size_t>(index)];
    }
    py::dict entry;
    entry["tick"] = placement.tick;
    entry["resources"] = resources;
    list.append(entry);
  }
  return list;
}

py::dict events(const sim::Replay& replay) {
  std::vector<std::int64_t> tick;
  std::vector<int> robot, resource;
  for (const sim::ReplayEvent& event : replay.events) {
    tick.push_back(event.tick);
    robot.push_back(event.robot);
    resource.push_back(event.resource);
  }
  py::dict columns;
  columns["tick"] = column(tick);
  columns["robot"] = column(robot);
  columns["resource"] = column(resource);
  return columns;
}

py::dict read_replay(const std::filesystem::path& path) {
  const sim::Replay replay = sim::read_replay(path.string());
  std::vector<std::int64_t> tick;
  std::vector<int> delivered, pheromones;
  for (const sim::ReplayFrame& frame : replay.frames) {
    tick.push_back(frame.tick);
    delivered.push_back(frame.delivered);
    pheromones.push_back(static_cast<int>(frame.pheromones.size()));
  }
  py::dict result;
  result["header"] = py::module_::import("json").attr("loads")(replay.header.dump());
  result["ticks_per_second"] = replay.header.at("world").at("ticks_per_second").get<double>();
  result["placements"] = placements(replay);
  result["events"] = events(replay);
  result["tick"] = column(tick);
  result["delivered"] = column(delivered);
  result["pheromones"] = column(pheromones);
  result["x"] = per_robot<double>(replay, [](const sim::ReplayRobot& robot) { return robot.x; });
  result["y"] = per_robot<double>(replay, [](const sim::ReplayRobot& robot) { return robot.y; });
  result["heading"] = per_robot<double>(replay, [](const sim::ReplayRobot& robot) { return robot.heading; });
  result["state"] = per_robot<std::uint8_t>(
      replay, [](const sim::ReplayRobot& robot) { return static_cast<std::uint8_t>(robot.state); });
  result["strategy"] = per_robot<std::uint8_t>(
      replay, [](const sim::ReplayRobot& robot) { return static_cast<std::uint8_t>(robot.strategy); });
  return result;
}

}  // namespace

void bind_replays(py::module_& module) {
  module.def("read_replay", &read_replay, py::arg("path"),
             "A replay file (forage record / forage evaluate --replay; docs/replay-format.md), read by forage's own "
             "reader: header (dict), ticks_per_second, placements (list of {tick, resources: K x 2}), events "
             "(tick, robot, resource: -1 for a delivery, else the index into the last placement at or before "
             "the tick), and per frame tick, delivered, pheromones (trails shown), x, y, heading, state (frames x "
             "robots; 0 searching, 1 travelling, 2 returning, 3 carrying) and strategy (ADMA's choice: 0 CPFA_u, "
             "1 CPFA_c). A file that is not a whole replay raises ValueError naming it.");
}

}  // namespace forage::python
