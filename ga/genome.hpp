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
  // Where the GA searches this gene when its encoding is `scaled` (see
  // GenomeSpec::to_unit): 0 = linearly over [low, high]; > 0 = logarithmically
  // above low + knee, linearly below it, so values near `low` (where a gene's
  // good values crowd, such as a small probability) get as much room as the
  // rest of the range.
  double knee = 0.0;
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

  // The search coordinate of gene `index`: u = log(1 + (x - low) / knee) /
  // log(1 + range / knee) in [0, 1] (u = (x - low) / range when knee is 0),
  // and its inverse. Monotone, low -> 0, high -> 1.
  double to_unit(Eigen::Index index, double value) const;
  double from_unit(Eigen::Index index, double unit) const;

 private:
  std::vector<GeneSpec> genes_;
  Eigen::VectorXd low_, high_, range_;
};

// `value` folded back into [low, high] by mirror reflection at the bounds
// (repeatedly, so any finite value lands inside). A non-finite value gives low.
double reflect_into_bounds(double value, double low, double high);

// A population: one row per individual. `fitness` and `trial_scores` belong to
// `genomes` (fitness(i) = mean of trial_scores.row(i), or of every trial the
// individual has had when elite scores accumulate); both are empty until the
// population has been evaluated. With adaptive trials (GaSettings::adaptive_trials)
// a genome dropped from the generation's race was run on the first trials only:
// the rest of its trial_scores row is NaN (not run).
struct Population {
  Eigen::MatrixXd genomes;       // individuals x genes
  Eigen::VectorXd fitness;       // individuals, maximised
  Eigen::MatrixXd trial_scores;  // individuals x trials of the last evaluation
  // Per individual, for the GA (empty for other optimisers): the mutation step
  // size it carries (a fraction of the search range) and how many trials its
  // fitness is the mean of (more than trial_scores.cols() for an elite whose
  // scores accumulate).
  Eigen::VectorXd step_sizes;
  Eigen::VectorXd trial_counts;

  Eigen::Index size() const { return genomes.rows(); }
  // How many of this generation's trials individual `index` was run on: the
  // leading entries of its trial_scores row that are not NaN.
  Eigen::Index trials_run(Eigen::Index index) const;
  // Whether it was run on every trial of the generation (it finished the race).
  bool fully_evaluated(Eigen::Index index) const { return trials_run(index) == trial_scores.cols(); }
};

}  // namespace forage::ga
