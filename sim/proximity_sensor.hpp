#pragma once
// One foot-bot proximity sensor as ARGoS simulates it (docs/model.md,
// "Sensing"): its ray against another robot's body, and what it reads.
#include <cmath>
#include <limits>

namespace forage::sim {

// A sensor's ray in the world frame: it points along the sensor's direction
// (sensor_x, sensor_y) in the robot's frame, turned by the robot's heading
// (heading_x, heading_y), and starts on the rim of the robot's body of
// `radius` at (x, y).
struct SensorRay {
  double origin_x, origin_y, direction_x, direction_y;
};

inline SensorRay sensor_ray(double x, double y, double heading_x, double heading_y, double sensor_x, double sensor_y,
                            double radius) {
  const double ux = heading_x * sensor_x - heading_y * sensor_y, uy = heading_x * sensor_y + heading_y * sensor_x;
  return {x + radius * ux, y + radius * uy, ux, uy};
}

// Distance along a ray (origin, unit direction) to a disc, or infinity when
// the ray misses it. A ray that starts inside the disc does not see it: ARGoS
// casts the ring's rays with chipmunk's segment query, which reports only
// where a segment enters a shape, and a sensor on a rim pressed into another
// body starts inside it.
inline double ray_to_disc(double origin_x, double origin_y, double direction_x, double direction_y, double centre_x,
                          double centre_y, double radius) {
  const double wx = origin_x - centre_x, wy = origin_y - centre_y;
  const double c = wx * wx + wy * wy - radius * radius;
  if (c < 0) return std::numeric_limits<double>::infinity();
  const double b = wx * direction_x + wy * direction_y;
  if (b >= 0) return std::numeric_limits<double>::infinity();  // pointing away
  const double discriminant = b * b - c;
  if (discriminant < 0) return std::numeric_limits<double>::infinity();
  return -b - std::sqrt(discriminant);
}

// What a foot-bot proximity sensor reads for an obstacle `distance` metres
// along its ray: ARGoS's foot-bot sensor (not the generic ring's exp(-d)) is
// saturated within about a centimetre and falls off as 1 / distance beyond.
inline double footbot_proximity_reading(double distance) {
  constexpr double kSaturation = 0.009889556, kScale = 0.0100527, kOffset = 0.000163144;
  return distance < kSaturation ? 1.0 : kScale / (distance + kOffset);
}

}  // namespace forage::sim
