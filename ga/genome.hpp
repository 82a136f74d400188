#pragma once
// Bounded real genomes: what a gene is (name, bounds, how it is first drawn),
// and the population the GA evolves. Nothing here knows about robots.
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/random.hpp"

namespace forage::ga {

// One genome: one value per gene, in the order of the GenomeSpec.
using Genome = Eigen::VectorXd;

// How a gene's value is drawn for the initial population.
enum class InitialDraw {
  uniform,      // U(low, high)
  exponential,  // low + Exp(rate), reflected into [low, high] like a mutation
};

struct GeneSpec {
  std::string name;
  double low = 0.0;
  double high = 1.0;
  InitialDraw draw = InitialDraw::uniform;
  double rate = 1.0;  // of the exponential draw (mean 1 / rate above `low`); unused for uniform
};

// The genes of a problem. Immutable once built; the constructor validates
// (non-empty unique names, finite low < high, positive exponential rates) and
// throws std::invalid_argument otherwise.
class GenomeSpec {
 public:
  GenomeSpec() = default;
  explicit GenomeSpec(std::vector<GeneSpec> genes);

  Eigen::Index size() const { return static_cast<Eigen::Index>(genes_.size()); }
  const std::vector<GeneSpec>& genes() const { return genes_; }
  const GeneSpec& gene(Eigen::Index index) const { return genes_[static_cast<std::size_t>(index)]; }
  std::vector<std::string> names() const;
  const Eigen::VectorXd& low() const { return low_; }
  const Eigen::VectorXd& high() const { return high_; }
  const Eigen::VectorXd& range() const { return range_; }  // high - low, > 0

  // True when `genome` has one finite value per gene, each within its bounds.
  bool contains(const Eigen::Ref<const Genome>& genome) const;
  // One initial genome, each gene by its InitialDraw, genes drawn in order.
  void draw(Random& random, Eigen::Ref<Genome> genome) const;

 private:
  std::vector<GeneSpec> genes_;
  Eigen::VectorXd low_, high_, range_;
};

// `value` folded back into [low, high] by mirror reflection at the bounds
// (repeatedly, so any finite value lands inside). A non-finite value gives low.
double reflect_into_bounds(double value, double low, double high);

// A population: one row per individual. `fitness` and `trial_scores` belong to
// `genomes` (fitness(i) = mean of trial_scores.row(i)); both are empty until
// the population has been evaluated.
struct Population {
  Eigen::MatrixXd genomes;       // individuals x genes
  Eigen::VectorXd fitness;       // individuals, maximised
  Eigen::MatrixXd trial_scores;  // individuals x trials, every trial kept

  Eigen::Index size() const { return genomes.rows(); }
};

}  // namespace forage::ga
