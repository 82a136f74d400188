#include "ga/uh_cmaes.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <numeric>
#include <vector>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

namespace forage::ga {

namespace {

constexpr double initial_step = 0.3;
constexpr double theta = 0.2;           // the rank-change quantile of Hansen et al.
constexpr double alpha = 1.5;           // evaluations factor when noise decides
constexpr double largest_step = 1.0;    // the step size stays within the unit cube's scale
constexpr double smallest_step = 1e-10;
constexpr std::string_view state_tag = "uh-cmaes 1";

// The CMA-ES and uncertainty-handling state saved between generations.
struct CmaState {
  Eigen::VectorXd mean, path_sigma, path_c;
  Eigen::MatrixXd covariance;
  double step = initial_step;
  double evaluations_per_candidate = 1.0;  // n, real-valued; ceil() is used
  std::int64_t updates = 0;                // CMA generations done (for h_sigma)
};

void put_real(std::string& bytes, double value) {
  const auto bits = std::bit_cast<std::uint64_t>(value);
  for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<char>((bits >> (8 * i)) & 0xffU));
}

double take_real(const std::string& bytes, std::size_t& at) {
  if (at + 8 > bytes.size()) throw ProblemError("uh-cmaes: the saved optimizer state is truncated");
  std::uint64_t bits = 0;
  for (int i = 0; i < 8; ++i) bits |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
  at += 8;
  return std::bit_cast<double>(bits);
}

std::string serialise(const CmaState& cma) {
  std::string bytes(state_tag);
  const auto genes = cma.mean.size();
  put_real(bytes, static_cast<double>(genes));
  put_real(bytes, cma.step);
  put_real(bytes, cma.evaluations_per_candidate);
  put_real(bytes, static_cast<double>(cma.updates));
  for (const Eigen::VectorXd* vector : {&cma.mean, &cma.path_sigma, &cma.path_c})
    for (Eigen::Index g = 0; g < genes; ++g) put_real(bytes, (*vector)(g));
  for (Eigen::Index r = 0; r < genes; ++r)
    for (Eigen::Index c = 0; c < genes; ++c) put_real(bytes, cma.covariance(r, c));
  return bytes;
}

CmaState parse(const std::string& bytes, Eigen::Index genes) {
  if (bytes.compare(0, state_tag.size(), state_tag) != 0)
    throw ProblemError("uh-cmaes: the checkpoint's optimizer state is not a uh-cmaes state (another optimizer's run?)");
  std::size_t at = state_tag.size();
  if (take_real(bytes, at) != static_cast<double>(genes))
    throw ProblemError("uh-cmaes: the saved state has another gene count than the problem");
  CmaState cma;
  cma.step = take_real(bytes, at);
  cma.evaluations_per_candidate = take_real(bytes, at);
  cma.updates = static_cast<std::int64_t>(take_real(bytes, at));
  for (Eigen::VectorXd* vector : {&cma.mean, &cma.path_sigma, &cma.path_c}) {
    vector->resize(genes);
    for (Eigen::Index g = 0; g < genes; ++g) (*vector)(g) = take_real(bytes, at);
  }
  cma.covariance.resize(genes, genes);
  for (Eigen::Index r = 0; r < genes; ++r)
    for (Eigen::Index c = 0; c < genes; ++c) cma.covariance(r, c) = take_real(bytes, at);
  if (at != bytes.size()) throw ProblemError("uh-cmaes: unexpected bytes after the saved optimizer state");
  return cma;
}

// Unit coordinates <-> genes, in the encoding's search coordinates.
double gene_of(const GenomeSpec& spec, Encoding encoding, Eigen::Index g, double unit) {
  const double gene = encoding == Encoding::scaled ? spec.from_unit(g, unit) : spec.low()(g) + unit * spec.range()(g);
  return std::clamp(gene, spec.low()(g), spec.high()(g));
}

double unit_of(const GenomeSpec& spec, Encoding encoding, Eigen::Index g, double gene) {
  if (encoding == Encoding::scaled) return spec.to_unit(g, gene);
  return (gene - spec.low()(g)) / spec.range()(g);
}

CmaState initial_state(const GenomeSpec& spec, const GaSettings& settings, Random& random) {
  const Eigen::Index genes = spec.size();
  CmaState cma;
  Genome genome(genes);
  draw_initial(spec, settings.encoding, random, genome);
  cma.mean.resize(genes);
  for (Eigen::Index g = 0; g < genes; ++g) cma.mean(g) = unit_of(spec, settings.encoding, g, genome(g));
  cma.path_sigma.setZero(genes);
  cma.path_c.setZero(genes);
  cma.covariance.setIdentity(genes, genes);
  cma.evaluations_per_candidate = settings.trials;
  return cma;
}

// Ranks (1 = best, larger fitness first; earlier index first on ties) of `values`.
std::vector<double> ranks_of(const std::vector<double>& values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] > values[b]; });
  std::vector<double> ranks(values.size());
  for (std::size_t r = 0; r < order.size(); ++r) ranks[order[r]] = static_cast<double>(r + 1);
  return ranks;
}

// Hansen et al.'s Delta^lim_theta(R): the theta/2 quantile of the rank
// distances |k - R| over the other positions k = 1 .. count - 1.
double rank_change_limit(double rank, std::size_t count) {
  std::vector<double> distances;
  for (std::size_t k = 1; k < count; ++k) distances.push_back(std::abs(static_cast<double>(k) - rank));
  std::sort(distances.begin(), distances.end());
  const auto index = static_cast<std::size_t>(std::round(theta / 2.0 * static_cast<double>(distances.size() - 1)));
  return distances[index];
}

}  // namespace

double uh_cmaes_noise_measure(const std::vector<double>& first, const std::vector<double>& again) {
  std::vector<double> all = first;
  all.insert(all.end(), again.begin(), again.end());
  const std::vector<double> ranks = ranks_of(all);
  double sum = 0.0;
  for (std::size_t i = 0; i < again.size(); ++i) {
    const double old_rank = ranks[i], new_rank = ranks[first.size() + i];
    const double change = std::abs(new_rank - old_rank) - 1.0;
    sum += 2.0 * change - rank_change_limit(new_rank - (new_rank > old_rank ? 1.0 : 0.0), all.size()) -
           rank_change_limit(old_rank - (old_rank > new_rank ? 1.0 : 0.0), all.size());
  }
  return sum / static_cast<double>(again.size());
}

int uh_cmaes_reevaluated(int population) {
  return std::min(population, std::max(2, static_cast<int>(std::lround(population / 10.0))));
}

double uh_cmaes_evaluations_per_candidate(const GaState& state) {
  if (state.optimizer_state.empty()) return state.settings.trials;
  return parse(state.optimizer_state, static_cast<Eigen::Index>(state.gene_names.size())).evaluations_per_candidate;
}

namespace {

class UhCmaes {
 public:
  UhCmaes(Problem& problem, GaState& state) : problem_(problem), state_(state), spec_(problem.spec()) {
    const Eigen::Index genes = spec_.size();
    const double n = static_cast<double>(genes);
    lambda_ = state_.settings.population;
    mu_ = lambda_ / 2;
    weights_.resize(mu_);
    for (int i = 0; i < mu_; ++i) weights_(i) = std::log(mu_ + 0.5) - std::log(i + 1.0);
    weights_ /= weights_.sum();
    mu_eff_ = 1.0 / weights_.squaredNorm();
    c_sigma_ = (mu_eff_ + 2.0) / (n + mu_eff_ + 5.0);
    d_sigma_ = 1.0 + 2.0 * std::max(0.0, std::sqrt((mu_eff_ - 1.0) / (n + 1.0)) - 1.0) + c_sigma_;
    c_c_ = (4.0 + mu_eff_ / n) / (n + 4.0 + 2.0 * mu_eff_ / n);
    c_1_ = 2.0 / ((n + 1.3) * (n + 1.3) + mu_eff_);
    c_mu_ = std::min(1.0 - c_1_, 2.0 * (mu_eff_ - 2.0 + 1.0 / mu_eff_) / ((n + 2.0) * (n + 2.0) + mu_eff_));
    chi_n_ = std::sqrt(n) * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));
    reevaluated_ = uh_cmaes_reevaluated(lambda_);
    largest_evaluations_ = 4.0 * state_.settings.trials;
    step_growth_ = 1.0 + 2.0 / (n + 10.0);
  }

  void step() {
    const auto started = std::chrono::steady_clock::now();
    const Eigen::Index genes = spec_.size();
    if (state_.generation == 0 && state_.gene_names.empty()) state_.gene_names = spec_.names();
    if (spec_.names() != state_.gene_names)
      throw ProblemError(fmt::format("{}: its genes do not match the run's genes (a different problem?)", problem_.name()));
    CmaState cma = state_.optimizer_state.empty() ? initial_state(spec_, state_.settings, state_.random)
                                                  : parse(state_.optimizer_state, genes);

    // Sample lambda candidates: x = m + step * B D z, reflected into [0, 1].
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(cma.covariance);
    const Eigen::MatrixXd basis = eigen.eigenvectors();
    const Eigen::VectorXd scales = eigen.eigenvalues().cwiseMax(1e-20).cwiseSqrt();
    Eigen::MatrixXd unit(lambda_, genes);
    Eigen::VectorXd z(genes);
    for (int k = 0; k < lambda_; ++k) {
      for (Eigen::Index g = 0; g < genes; ++g) z(g) = state_.random.normal(0.0, 1.0);
      const Eigen::VectorXd x = cma.mean + cma.step * (basis * scales.cwiseProduct(z));
      for (Eigen::Index g = 0; g < genes; ++g) unit(k, g) = reflect_into_bounds(x(g), 0.0, 1.0);
    }
    Population& population = state_.population;
    population.genomes.resize(lambda_, genes);
    for (int k = 0; k < lambda_; ++k)
      for (Eigen::Index g = 0; g < genes; ++g)
        population.genomes(k, g) = gene_of(spec_, state_.settings.encoding, g, unit(k, g));
    population.step_sizes.resize(0);
    population.trial_counts.resize(0);

    // Evaluate on n common seeds, re-evaluate the first lambda_r on n others.
    const auto n = static_cast<std::size_t>(std::ceil(cma.evaluations_per_candidate - 1e-9));
    std::vector<std::uint64_t> seeds(2 * n);
    for (auto& seed : seeds) seed = state_.random.next();
    state_.trial_seeds.assign(seeds.begin(), seeds.begin() + static_cast<std::ptrdiff_t>(n));
    evaluate_checked(problem_, population.genomes, state_.trial_seeds, population.trial_scores);
    mean_fitness(population.trial_scores, population.fitness);
    Eigen::MatrixXd again_scores;
    const std::vector<std::uint64_t> again_seeds(seeds.begin() + static_cast<std::ptrdiff_t>(n), seeds.end());
    evaluate_checked(problem_, population.genomes.topRows(reevaluated_), again_seeds, again_scores);
    Eigen::VectorXd again_fitness;
    mean_fitness(again_scores, again_fitness);
    state_.evaluations += static_cast<std::int64_t>((lambda_ + reevaluated_) * n);

    std::vector<double> first(population.fitness.data(), population.fitness.data() + lambda_);
    std::vector<double> again(again_fitness.data(), again_fitness.data() + reevaluated_);
    const double noise = uh_cmaes_noise_measure(first, again);
    for (int k = 0; k < reevaluated_; ++k) population.fitness(k) = 0.5 * (population.fitness(k) + again_fitness(k));

    update(cma, unit, basis, scales);
    if (noise > 0.0) {
      if (cma.evaluations_per_candidate * alpha <= largest_evaluations_)
        cma.evaluations_per_candidate *= alpha;
      else {
        cma.evaluations_per_candidate = largest_evaluations_;
        cma.step = std::min(largest_step, cma.step * step_growth_);
      }
    } else {
      cma.evaluations_per_candidate = std::max(1.0, cma.evaluations_per_candidate / std::pow(alpha, 0.25));
    }
    state_.optimizer_state = serialise(cma);
    record_generation(state_, spec_, std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  }

 private:
  // The CMA-ES update from the ranked candidates (Hansen's tutorial, maximising).
  void update(CmaState& cma, const Eigen::MatrixXd& unit, const Eigen::MatrixXd& basis, const Eigen::VectorXd& scales) {
    const Eigen::Index genes = spec_.size();
    std::vector<Eigen::Index> order;
    fittest_first(state_.population.fitness, order);
    Eigen::MatrixXd steps(genes, mu_);  // y_i = (x_i:lambda - m) / step
    for (int i = 0; i < mu_; ++i)
      steps.col(i) = (unit.row(order[static_cast<std::size_t>(i)]).transpose() - cma.mean) / cma.step;
    const Eigen::VectorXd mean_step = steps * weights_;
    cma.mean += cma.step * mean_step;
    const Eigen::MatrixXd inverse_root = basis * scales.cwiseInverse().asDiagonal() * basis.transpose();
    cma.path_sigma = (1.0 - c_sigma_) * cma.path_sigma +
                     std::sqrt(c_sigma_ * (2.0 - c_sigma_) * mu_eff_) * (inverse_root * mean_step);
    ++cma.updates;
    const double decay = 1.0 - std::pow(1.0 - c_sigma_, 2.0 * static_cast<double>(cma.updates));
    const bool h_sigma =
        cma.path_sigma.norm() / std::sqrt(decay) < (1.4 + 2.0 / (static_cast<double>(genes) + 1.0)) * chi_n_;
    cma.path_c = (1.0 - c_c_) * cma.path_c + (h_sigma ? std::sqrt(c_c_ * (2.0 - c_c_) * mu_eff_) : 0.0) * mean_step;
    Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(genes, genes);
    for (int i = 0; i < mu_; ++i) rank_mu += weights_(i) * steps.col(i) * steps.col(i).transpose();
    cma.covariance = (1.0 - c_1_ - c_mu_) * cma.covariance +
                     c_1_ * (cma.path_c * cma.path_c.transpose() +
                             (h_sigma ? 0.0 : c_c_ * (2.0 - c_c_)) * cma.covariance) +
                     c_mu_ * rank_mu;
    cma.covariance = 0.5 * (cma.covariance + cma.covariance.transpose());  // symmetric to the last bit
    cma.step *= std::exp((c_sigma_ / d_sigma_) * (cma.path_sigma.norm() / chi_n_ - 1.0));
    cma.step = std::clamp(cma.step, smallest_step, largest_step);
  }

  Problem& problem_;
  GaState& state_;
  const GenomeSpec& spec_;
  int lambda_ = 0, mu_ = 0, reevaluated_ = 0;
  Eigen::VectorXd weights_;
  double mu_eff_ = 0, c_sigma_ = 0, d_sigma_ = 0, c_c_ = 0, c_1_ = 0, c_mu_ = 0, chi_n_ = 0;
  double largest_evaluations_ = 0, step_growth_ = 0;
};

}  // namespace

StopReason run_uh_cmaes(Problem& problem, GaState& state, const std::function<bool(const GaState&)>& after_generation) {
  const auto session_start = std::chrono::steady_clock::now();
  UhCmaes optimizer(problem, state);
  for (;;) {
    const double session =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - session_start).count();
    const StopReason reason = stop_reason_of(state, session);
    if (reason != StopReason::none) return reason;
    optimizer.step();
    if (after_generation && !after_generation(state)) return StopReason::requested;
  }
}

}  // namespace forage::ga
