#pragma once
// DDSA as DDSA-ARGoS runs it (docs/model.md, "DDSA"): each robot walks its
// own square spiral one searcher gap at a time; the N spirals interleave one
// gap apart. Every robot first drives to the nest centre, where the spirals
// start. On a find it remembers where it was and which spiral point it was
// heading for, takes the resource home, drives back and carries on.
#include <array>
#include <cstdint>
#include <vector>

#include "sim/controller.hpp"
#include "sim/navigation.hpp"
#include "sim/strategy.hpp"

namespace forage::sim {

// Leg lengths in gaps of robot `number` (1..robots) on circuit `circuit`, in
// the order north, east, south, west.
std::array<std::int64_t, 4> ddsa_leg_lengths(int number, int robots, int circuit);
// The unit step of each leg, in the nest frame: DDSA-ARGoS's north is +x,
// east -y, south -x and west +y.
std::array<double, 2> ddsa_leg_direction(int leg);
// A place on a spiral: the corner the current leg ends at (metres, nest frame).
struct SpiralCursor {
  int circuit = 0;
  int leg = 0;  // 0..3: north, east, south, west
  double x = 0.0;
  double y = 0.0;
};
// Moves `cursor` on to the next corner of robot `number`'s spiral.
void advance_spiral(SpiralCursor& cursor, int number, int robots, double gap);

// The corners of robot `number`'s spiral from the nest outwards, in metres,
// ending with the first corner beyond `limit` clamped onto it.
std::vector<std::array<double, 2>> ddsa_corners(int number, int robots, double gap, double limit);

struct DdsaControllerSettings {
  NavigationSettings navigation;
  double searcher_gap = 0.18;  // m between neighbouring passes, and the length of one spiral step
  int circuits = 5;            // circuits of the spiral before the robot stops
};

class DdsaController {
 public:
  DdsaController(int robots, const DdsaControllerSettings& settings);
  void step(int robot, RobotIo& io);
  bool spiral_complete(int robot) const;

 private:
  enum class State : std::uint8_t { returning, resuming, searching };
  // Where a robot is on its spiral, one searcher gap at a time.
  struct SpiralStep {
    int circuit = 0;
    int leg = 0;
    std::int64_t steps_left = -1;  // in the current leg; -1 before the first
  };
  struct Robot {
    Navigator navigator;
    State state = State::returning;
    SpiralStep spiral;
    double return_x = 0.0, return_y = 0.0;  // where the last find was made
    double resume_x = 0.0, resume_y = 0.0;  // the spiral point it was heading for
  };

  bool next_step(SpiralStep& spiral, int number) const;
  void search(Robot& robot, int number, RobotIo& io);

  int robots_count_;
  DdsaControllerSettings settings_;
  Navigation navigation_;
  std::vector<Robot> robots_;
};

}  // namespace forage::sim
