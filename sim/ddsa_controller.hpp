#pragma once
// DDSA (SPEC section 5): each robot sweeps its own square spiral; the N
// spirals interleave one searcher gap apart. On a find the robot remembers
// where it was, takes the resource home, goes back and carries on; a robot
// whose spiral reaches the walls stops.
#include <array>
#include <cstdint>
#include <vector>

#include "sim/controller.hpp"

namespace forage::sim {

// Leg lengths in gaps of robot `number` (1..robots) on circuit `circuit`, in
// the order north, east, south, west.
std::array<std::int64_t, 4> ddsa_leg_lengths(int number, int robots, int circuit);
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

class DdsaController : public Controller {
 public:
  DdsaController(int robots, double gap);
  void handle(int robot, RobotIo& io) override;
  bool spiral_complete(int robot) const { return robots_[static_cast<std::size_t>(robot)].state == State::done; }

 private:
  enum class State : std::uint8_t { start, sweeping, returning, resuming, done };
  struct Robot {
    State state = State::start;
    SpiralCursor spiral;  // where the current leg ends
    double resume_x = 0.0, resume_y = 0.0;  // where the last find was made
  };

  void next_corner(Robot& robot, int number, double limit);
  void sweep(Robot& robot, RobotIo& io);

  int robots_count_;
  double gap_;
  std::vector<Robot> robots_;
};

}  // namespace forage::sim
