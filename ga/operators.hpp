#pragma once
// Variation and selection operators. Each takes the GA's Random explicitly and
// draws from it in a fixed order, so a seed fixes every choice.
#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/random.hpp"
#include "ga/genome.hpp"

namespace forage::ga {

enum class Crossover {
  uniform,    // each gene from either parent with probability 1/2
  blx_alpha,  // each gene U[min - alpha d, max + alpha d], d = |a - b|, reflected into bounds
  sbx,        // simulated binary crossover (Deb & Agrawal), bounded form, index eta
};

// The YAML spellings, in enum order; to_string/crossover_from_string convert.
inline constexpr std::array<std::string_view, 3> crossover_names{"uniform", "blx_alpha", "sbx"};
std::string_view to_string(Crossover crossover);
std::optional<Crossover> crossover_from_string(std::string_view name);

// Tournament selection: draws `size` individuals uniformly with replacement
// and returns the index of the fittest (the first drawn on ties). With size 2
// and all fitnesses distinct, the individual of rank r (0 = best) of n is
// picked with probability (2 (n - r) - 1) / n^2.
Eigen::Index tournament_select(const Eigen::VectorXd& fitness, int size, Random& random);

// Every index ordered fittest first (lower index
// first on ties). `order` is scratch storage, reused between calls.
void fittest_first(const Eigen::VectorXd& fitness, std::vector<Eigen::Index>& order);

struct CrossoverSettings {
  Crossover kind = Crossover::uniform;
  double blx_alpha = 0.5;  // BLX-alpha extension on each side, as a fraction of |a - b|
  double sbx_eta = 15.0;   // SBX distribution index: larger keeps children closer to the parents
};

// One child of parents `a` and `b` (same length as spec), always within bounds.
void crossover(const CrossoverSettings& settings, const GenomeSpec& spec, const Eigen::Ref<const Genome>& a,
               const Eigen::Ref<const Genome>& b, Eigen::Ref<Genome> child, Random& random);
void crossover_uniform(const Eigen::Ref<const Genome>& a, const Eigen::Ref<const Genome>& b, Eigen::Ref<Genome> child,
                       Random& random);
void crossover_blx(double alpha, const GenomeSpec& spec, const Eigen::Ref<const Genome>& a,
                   const Eigen::Ref<const Genome>& b, Eigen::Ref<Genome> child, Random& random);
// Each gene is crossed with probability 1/2 (the usual SBX convention) and the
// child takes one of the two SBX offspring values at random; uncrossed genes
// come from `a`.
void crossover_sbx(double eta, const GenomeSpec& spec, const Eigen::Ref<const Genome>& a,
                   const Eigen::Ref<const Genome>& b, Eigen::Ref<Genome> child, Random& random);

// Gaussian mutation: each gene independently with probability `rate` gets
// N(0, sigma_fraction * range) added, then is reflected into its bounds.
// Returns how many genes were mutated.
int mutate_gaussian(const GenomeSpec& spec, double rate, double sigma_fraction, Eigen::Ref<Genome> genome,
                    Random& random);

}  // namespace forage::ga
