#include "ga/operators.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace forage::ga {

std::string_view to_string(Crossover crossover) { return crossover_names[static_cast<std::size_t>(crossover)]; }

std::optional<Crossover> crossover_from_string(std::string_view name) {
  for (std::size_t i = 0; i < crossover_names.size(); ++i)
    if (crossover_names[i] == name) return static_cast<Crossover>(i);
  return std::nullopt;
}

Eigen::Index tournament_select(const Eigen::VectorXd& fitness, int size, Random& random) {
  const auto count = static_cast<std::uint64_t>(fitness.size());
  auto best = static_cast<Eigen::Index>(random.below(count));
  for (int round = 1; round < size; ++round) {
    const auto candidate = static_cast<Eigen::Index>(random.below(count));
    if (fitness(candidate) > fitness(best)) best = candidate;
  }
  return best;
}

void fittest_first(const Eigen::VectorXd& fitness, std::vector<Eigen::Index>& order) {
  order.resize(static_cast<std::size_t>(fitness.size()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](Eigen::Index left, Eigen::Index right) { return fitness(left) > fitness(right); });
}

void crossover_uniform(const Eigen::Ref<const Genome>& a, const Eigen::Ref<const Genome>& b, Eigen::Ref<Genome> child,
                       Random& random) {
  for (Eigen::Index g = 0; g < a.size(); ++g) child(g) = random.bernoulli(0.5) ? a(g) : b(g);
}

void crossover_blx(double alpha, const GenomeSpec& spec, const Eigen::Ref<const Genome>& a,
                   const Eigen::Ref<const Genome>& b, Eigen::Ref<Genome> child, Random& random) {
  for (Eigen::Index g = 0; g < a.size(); ++g) {
    const double low = std::min(a(g), b(g));
    const double high = std::max(a(g), b(g));
    const double extension = alpha * (high - low);
    child(g) = reflect_into_bounds(random.uniform(low - extension, high + extension), spec.low()(g), spec.high()(g));
  }
}

// The SBX spread factor for one side (Deb's bounded form): `beta` measures how
// far the bound is from the parents, relative to their distance.
static double sbx_spread(double u, double beta, double eta) {
  const double alpha = 2.0 - std::pow(beta, -(eta + 1.0));
  if (u <= 1.0 / alpha) return std::pow(u * alpha, 1.0 / (eta + 1.0));
  return std::pow(1.0 / (2.0 - u * alpha), 1.0 / (eta + 1.0));
}

void crossover_sbx(double eta, const GenomeSpec& spec, const Eigen::Ref<const Genome>& a,
                   const Eigen::Ref<const Genome>& b, Eigen::Ref<Genome> child, Random& random) {
  for (Eigen::Index g = 0; g < a.size(); ++g) {
    // Always draw the same three numbers per gene, crossed or not, so the
    // stream position does not depend on the parents' values.
    const bool crossed = random.bernoulli(0.5);
    const double u = random.uniform();
    const bool first = random.bernoulli(0.5);
    const double y1 = std::min(a(g), b(g));
    const double y2 = std::max(a(g), b(g));
    if (!crossed || y2 - y1 <= 1e-14 * spec.range()(g)) {
      child(g) = a(g);
      continue;
    }
    const double low = spec.low()(g), high = spec.high()(g);
    const double distance = y2 - y1;
    double value = 0.0;
    if (first) {
      const double spread = sbx_spread(u, 1.0 + 2.0 * (y1 - low) / distance, eta);
      value = 0.5 * ((y1 + y2) - spread * distance);
    } else {
      const double spread = sbx_spread(u, 1.0 + 2.0 * (high - y2) / distance, eta);
      value = 0.5 * ((y1 + y2) + spread * distance);
    }
    child(g) = std::isfinite(value) ? std::clamp(value, low, high) : a(g);
  }
}

void crossover(const CrossoverSettings& settings, const GenomeSpec& spec, const Eigen::Ref<const Genome>& a,
               const Eigen::Ref<const Genome>& b, Eigen::Ref<Genome> child, Random& random) {
  switch (settings.kind) {
    case Crossover::uniform:
      crossover_uniform(a, b, child, random);
      return;
    case Crossover::blx_alpha:
      crossover_blx(settings.blx_alpha, spec, a, b, child, random);
      return;
    case Crossover::sbx:
      crossover_sbx(settings.sbx_eta, spec, a, b, child, random);
      return;
  }
}

int mutate_gaussian(const GenomeSpec& spec, double rate, double sigma_fraction, Eigen::Ref<Genome> genome,
                    Random& random) {
  int mutated = 0;
  for (Eigen::Index g = 0; g < genome.size(); ++g) {
    if (!random.bernoulli(rate)) continue;
    const double step = random.normal(0.0, sigma_fraction * spec.range()(g));
    genome(g) = reflect_into_bounds(genome(g) + step, spec.low()(g), spec.high()(g));
    ++mutated;
  }
  return mutated;
}

}  // namespace forage::ga
