#include "ga/genome.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

namespace forage::ga {

GenomeSpec::GenomeSpec(std::vector<GeneSpec> genes) : genes_(std::move(genes)) {
  if (genes_.empty()) throw std::invalid_argument("a genome needs at least one gene");
  std::set<std::string> seen;
  const auto count = static_cast<Eigen::Index>(genes_.size());
  low_.resize(count);
  high_.resize(count);
  range_.resize(count);
  for (Eigen::Index i = 0; i < count; ++i) {
    const GeneSpec& gene = genes_[static_cast<std::size_t>(i)];
    if (gene.name.empty()) throw std::invalid_argument(fmt::format("gene {} has no name", i));
    if (!seen.insert(gene.name).second) throw std::invalid_argument(fmt::format("gene '{}' appears twice", gene.name));
    if (!std::isfinite(gene.low) || !std::isfinite(gene.high) || !(gene.low < gene.high))
      throw std::invalid_argument(
          fmt::format("gene '{}': bounds must be finite with low < high, got [{}, {}]", gene.name, gene.low, gene.high));
    if (gene.draw == InitialDraw::exponential && !(gene.rate > 0.0 && std::isfinite(gene.rate)))
      throw std::invalid_argument(fmt::format("gene '{}': exponential rate must be > 0, got {}", gene.name, gene.rate));
    if (!(gene.knee >= 0.0 && std::isfinite(gene.knee)))
      throw std::invalid_argument(fmt::format("gene '{}': knee must be >= 0, got {}", gene.name, gene.knee));
    low_(i) = gene.low;
    high_(i) = gene.high;
    range_(i) = gene.high - gene.low;
  }
}

std::vector<std::string> GenomeSpec::names() const {
  std::vector<std::string> result;
  result.reserve(genes_.size());
  for (const auto& gene : genes_) result.push_back(gene.name);
  return result;
}

bool GenomeSpec::contains(const Eigen::Ref<const Genome>& genome) const {
  if (genome.size() != size()) return false;
  for (Eigen::Index i = 0; i < size(); ++i)
    if (!std::isfinite(genome(i)) || genome(i) < low_(i) || genome(i) > high_(i)) return false;
  return true;
}

void GenomeSpec::draw(Random& random, Eigen::Ref<Genome> genome) const {
  for (Eigen::Index i = 0; i < size(); ++i) {
    const GeneSpec& gene = genes_[static_cast<std::size_t>(i)];
    switch (gene.draw) {
      case InitialDraw::uniform:
        genome(i) = random.uniform(gene.low, gene.high);
        break;
      case InitialDraw::exponential:
        genome(i) = reflect_into_bounds(gene.low + random.exponential(gene.rate), gene.low, gene.high);
        break;
    }
  }
}

double GenomeSpec::to_unit(Eigen::Index index, double value) const {
  const double knee = gene(index).knee;
  const double offset = value - low_(index);
  const double unit = knee > 0.0 ? std::log1p(offset / knee) / std::log1p(range_(index) / knee) : offset / range_(index);
  return std::clamp(unit, 0.0, 1.0);
}

double GenomeSpec::from_unit(Eigen::Index index, double unit) const {
  const double knee = gene(index).knee;
  const double offset =
      knee > 0.0 ? knee * std::expm1(unit * std::log1p(range_(index) / knee)) : unit * range_(index);
  return std::clamp(low_(index) + offset, low_(index), high_(index));
}

double reflect_into_bounds(double value, double low, double high) {
  if (!std::isfinite(value)) return low;
  if (value >= low && value <= high) return value;
  const double range = high - low;
  if (!(range > 0.0)) return low;
  // Mirror reflection has period 2 * range: fold into [0, 2 range), then
  // mirror the upper half.
  double offset = std::fmod(value - low, 2.0 * range);
  if (offset < 0.0) offset += 2.0 * range;
  if (offset > range) offset = 2.0 * range - offset;
  const double result = low + offset;
  // Rounding can land a hair outside.
  return result < low ? low : (result > high ? high : result);
}

Eigen::Index Population::trials_run(Eigen::Index index) const {
  Eigen::Index run = 0;
  while (run < trial_scores.cols() && !std::isnan(trial_scores(index, run))) ++run;
  return run;
}

}  // namespace forage::ga
