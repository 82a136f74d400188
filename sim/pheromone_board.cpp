#include "sim/pheromone_board.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace forage::sim {

void PheromoneBoard::clear() {
  pheromones_.clear();
  next_expiry_ = std::numeric_limits<double>::infinity();
}

void PheromoneBoard::lay(double x, double y, double time, double decay_rate) {
  // exp(-rate * age) < threshold  <=>  age > ln(1 / threshold) / rate.
  const double lifetime =
      decay_rate > 0 ? std::log(1.0 / kRemovalWeight) / decay_rate : std::numeric_limits<double>::infinity();
  pheromones_.push_back({x, y, time, decay_rate, time + lifetime});
  next_expiry_ = std::min(next_expiry_, time + lifetime);
}

void PheromoneBoard::remove_expired(double time) {
  if (time < next_expiry_) return;
  std::erase_if(pheromones_, [time](const Pheromone& pheromone) { return pheromone.expiry_time <= time; });
  next_expiry_ = std::numeric_limits<double>::infinity();
  for (const auto& pheromone : pheromones_) next_expiry_ = std::min(next_expiry_, pheromone.expiry_time);
}

double PheromoneBoard::weight(const Pheromone& pheromone, double time) {
  return std::exp(-pheromone.decay_rate * (time - pheromone.laid_time));
}

int PheromoneBoard::pick(double time, Random& random) const {
  if (pheromones_.empty()) return -1;
  double total = 0.0;
  for (const auto& pheromone : pheromones_) total += weight(pheromone, time);
  const double target = random.uniform() * total;
  double cumulative = 0.0;
  for (std::size_t i = 0; i < pheromones_.size(); ++i) {
    cumulative += weight(pheromones_[i], time);
    if (target < cumulative) return static_cast<int>(i);
  }
  return static_cast<int>(pheromones_.size()) - 1;
}

double poisson_cdf(int k, double lambda) {
  double term = std::exp(-lambda);
  double sum = term;
  for (int i = 1; i <= k; ++i) {
    term *= lambda / i;
    sum += term;
  }
  return std::min(sum, 1.0);
}

}  // namespace forage::sim
