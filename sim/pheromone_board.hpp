#pragma once
// The swarm's virtual pheromones (docs/model.md section 4, step 4). Robots lay and read
// them only at the nest, so the board models what the nest broadcasts. Each
// pheromone keeps the decay rate of the robot that laid it.
#include <cstdint>
#include <vector>

#include "core/random.hpp"

namespace forage::sim {

struct Pheromone {
  double x;           // metres
  double y;
  double laid_time;   // simulated seconds
  double decay_rate;  // per second
  double expiry_time; // when the weight falls below the removal threshold
};

class PheromoneBoard {
 public:
  static constexpr double kRemovalWeight = 0.001;

  void reserve(std::size_t capacity) { pheromones_.reserve(capacity); }
  void clear();

  void lay(double x, double y, double time, double decay_rate);
  // Removes pheromones whose weight has fallen below kRemovalWeight.
  void remove_expired(double time);
  // Weight exp(-decay_rate * (time - laid_time)).
  static double weight(const Pheromone& pheromone, double time);
  // One active pheromone drawn with probability proportional to its weight, or -1.
  int pick(double time, Random& random) const;

  int active() const { return static_cast<int>(pheromones_.size()); }
  const std::vector<Pheromone>& pheromones() const { return pheromones_; }

 private:
  std::vector<Pheromone> pheromones_;
  double next_expiry_ = 1.0e300;
};

// POIS(k; lambda) = e^-lambda * sum_{i=0..k} lambda^i / i!  (Poisson CDF).
double poisson_cdf(int k, double lambda);

}  // namespace forage::sim
