#include "sim/placement.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "core/input_error.hpp"

namespace forage::sim {

const char* basic_distribution_name(BasicDistribution distribution) {
  switch (distribution) {
    case BasicDistribution::uniform: return "uniform";
    case BasicDistribution::clustered: return "clustered";
    case BasicDistribution::powerlaw: return "powerlaw";
  }
  return "?";
}

std::vector<int> powerlaw_pile_sizes(int total) {
  std::vector<int> sizes;
  const int tier_share = total / 5;
  int placed = 0;
  for (int pile = 1; pile <= 64; pile *= 4)
    for (int i = 0; i < tier_share / pile; ++i) {
      sizes.push_back(pile);
      placed += pile;
    }
  for (int left = total - placed; left > 0; left -= 256) sizes.push_back(std::min(left, 256));
  std::sort(sizes.begin(), sizes.end(), std::greater<>());  // largest first: they are hardest to fit
  return sizes;
}

std::vector<int> cluster_sizes(int total, int clusters) {
  std::vector<int> sizes(static_cast<std::size_t>(clusters), total / clusters);
  for (int i = 0; i < total % clusters; ++i) ++sizes[static_cast<std::size_t>(i)];
  return sizes;
}

namespace {

constexpr int kAttemptsPerPile = 20000;

struct Region {
  double limit;           // |x|, |y| <= limit
  double nest_clearance;  // distance from the nest centre >= this
};

// Offsets of a square (or nearly square) pile of `size` on a grid: rows of
// ceil(sqrt(size)) filled in order, centred on the origin.
void pile_offsets(int size, double grid, std::vector<double>& dx, std::vector<double>& dy) {
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(size)) - 1e-9));
  const int rows = (size + side - 1) / side;
  dx.clear();
  dy.clear();
  for (int i = 0; i < size; ++i) {
    dx.push_back((i % side - (side - 1) / 2.0) * grid);
    dy.push_back((i / side - (rows - 1) / 2.0) * grid);
  }
}

bool fits(const ResourceField& field, const Region& region, double x, double y, double clearance) {
  if (std::abs(x) > region.limit || std::abs(y) > region.limit) return false;
  if (x * x + y * y < region.nest_clearance * region.nest_clearance) return false;
  return field.find_within(x, y, clearance) < 0;
}

// Places one pile with its centre uniform in the region, every resource at
// least `clearance` from those already placed.
void place_pile(ResourceField& field, int size, const Region& region, double grid, double clearance, Random& random,
                std::vector<double>& dx, std::vector<double>& dy) {
  pile_offsets(size, grid, dx, dy);
  for (int attempt = 0; attempt < kAttemptsPerPile; ++attempt) {
    const double centre_x = random.uniform(-region.limit, region.limit);
    const double centre_y = random.uniform(-region.limit, region.limit);
    bool all_fit = true;
    for (std::size_t i = 0; i < dx.size() && all_fit; ++i)
      all_fit = fits(field, region, centre_x + dx[i], centre_y + dy[i], clearance);
    if (!all_fit) continue;
    for (std::size_t i = 0; i < dx.size(); ++i) field.add(centre_x + dx[i], centre_y + dy[i]);
    return;
  }
  throw std::runtime_error(fmt::format(
      "cannot place a pile of {} resources after {} attempts: the arena is too full for the spacing rules "
      "(lower resources or raise arena_size)",
      size, kAttemptsPerPile));
}

// How much of the free ground random placement can cover, measured with
// place_resources itself (the largest count that placed for every one of 3-5
// seeds, resource_spacing 0.1 m, pile_grid 0.15 m, docs/model.md section 3):
// - uniform: resource discs of diameter resource_spacing covered 53% (5 m
//   arena), 52% (10 m) and 51.7% (20 m) of it; random sequential placement
//   of discs jams at 54.7% in the plane.
// - piles, each a rectangle of its grid grown by resource_spacing: clustered
//   79-94% (4 to 64 clusters, 5 to 30 m), powerlaw 140% (10 and 20 m).
//   Power-law footprints overlap because a pile offset by half a grid cell
//   from another keeps the spacing from all of it when pile_grid >= sqrt(2) x
//   resource_spacing (0.106 m > 0.1 m), and the attempts find such offsets
//   for the many small piles: they nest in the large ones. Equal clusters did
//   not, and without that room no footprints can overlap.
//   Where the largest pile is large for the arena the nest and the walls bind
//   first (one or two clusters in 10 m: 25% and 47%; powerlaw in 3 and 5 m:
//   38% and 72%), which only the width and nest checks below catch.
// The limits sit above every measured success, so a refusal is a layout
// random placement does not reach; a layout just under a limit may still
// fail after the attempts (exit 1, naming the pile).
constexpr double kUniformShare = 0.55;
constexpr double kPileShare = 1.0;
constexpr double kNestingPileShare = 1.5;

// What the piles of `distribution` need: the largest pile's extent and the
// area all piles cover with their clearance.
struct PileNeeds {
  double widest = 0.0;
  double area = 0.0;
  // The largest pile's width and the depth of its full rows (its last row may
  // be short), for the nest check.
  double largest_width = 0.0;
  double largest_full_depth = 0.0;
  int largest = 0;
};

PileNeeds pile_needs(BasicDistribution distribution, const Scenario& scenario) {
  PileNeeds needs;
  const double spacing = scenario.resource_spacing;
  if (distribution == BasicDistribution::uniform) {
    needs.area = std::numbers::pi * spacing * spacing / 4 * scenario.resources;
    return needs;
  }
  const auto sizes = distribution == BasicDistribution::clustered ? cluster_sizes(scenario.resources, scenario.clusters)
                                                                  : powerlaw_pile_sizes(scenario.resources);
  for (const int size : sizes) {
    if (size <= 0) continue;
    const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(size)) - 1e-9));
    const int rows = (size + side - 1) / side;
    const double width = (side - 1) * scenario.pile_grid, depth = (rows - 1) * scenario.pile_grid;
    needs.widest = std::max({needs.widest, width, depth});
    needs.area += (width + spacing) * (depth + spacing);
    if (size > needs.largest) {
      needs.largest = size;
      needs.largest_width = width;
      needs.largest_full_depth = (size / side - 1) * scenario.pile_grid;
    }
  }
  return needs;
}

double fillable_share(BasicDistribution distribution, const Scenario& scenario) {
  switch (distribution) {
    case BasicDistribution::uniform: return kUniformShare;
    case BasicDistribution::clustered: return kPileShare;
    case BasicDistribution::powerlaw: break;
  }
  const bool piles_nest = scenario.pile_grid >= std::sqrt(2.0) * scenario.resource_spacing;
  return piles_nest ? kNestingPileShare : kPileShare;
}

void check_basic_feasible(const Scenario& scenario, BasicDistribution distribution, const char* asked) {
  const double limit = scenario.half_size() - scenario.resource_wall_margin;
  if (limit <= 0)
    throw InputError(fmt::format("resource_wall_margin = {} m leaves no room for resources in arena_size = {} m",
                                 scenario.resource_wall_margin, scenario.arena_size));
  const double clear = std::min(scenario.nest_clearance, limit);
  const double free_area = 4 * limit * limit - std::numbers::pi * clear * clear;
  const PileNeeds needs = pile_needs(distribution, scenario);
  const std::string which = std::string(asked) == basic_distribution_name(distribution)
                                ? fmt::format("the {} distribution", asked)
                                : fmt::format("the {} distribution (which may lay them out {})", asked,
                                              basic_distribution_name(distribution));
  if (needs.widest > 2 * limit)
    throw InputError(fmt::format("resources = {} cannot be placed by {}: a pile is {:.1f} m wide, wider than the {:.1f} m "
                                 "the arena leaves inside resource_wall_margin (raise clusters or arena_size, or lower "
                                 "resources or pile_grid)",
                                 scenario.resources, which, needs.widest, 2 * limit));
  // A pile more than half the placement area wide and deep covers the nest
  // centre wherever it lies; unless a grid cell can hold the nest's clearance
  // disc, one of its resources is then too close to the nest.
  const bool nest_fits_in_a_cell = scenario.pile_grid / std::sqrt(2.0) >= scenario.nest_clearance;
  if (!nest_fits_in_a_cell && needs.largest_width > limit && needs.largest_full_depth > limit)
    throw InputError(fmt::format("resources = {} cannot be placed by {}: a pile of {} is {:.1f} m x {:.1f} m, so "
                                 "wherever it lies inside resource_wall_margin it comes closer to the nest centre "
                                 "than nest_clearance = {} m (raise clusters or arena_size, or lower resources)",
                                 scenario.resources, which, needs.largest, needs.largest_width,
                                 needs.largest_full_depth, scenario.nest_clearance));
  const double share = fillable_share(distribution, scenario);
  if (free_area <= 0 || needs.area > share * free_area)
    throw InputError(fmt::format(
        "resources = {} cannot be placed by {} in arena_size = {} m: with resource_spacing = {} m and pile_grid = {} m "
        "they need {:.0f}% of the free ground, more than the {:.0f}% random placement reaches (lower resources, or "
        "raise arena_size)",
        scenario.resources, which, scenario.arena_size, scenario.resource_spacing, scenario.pile_grid,
        free_area > 0 ? 100 * needs.area / free_area : 100.0, 100 * share));
}

}  // namespace

void check_placement_feasible(const Scenario& scenario, Distribution distribution) {
  const char* asked = distribution_name(distribution);
  if (scenario.resource_layout) {
    if (distribution == Distribution::jumble || distribution == Distribution::mystery)
      throw InputError(fmt::format("resources_file = {} gives the start layout of uniform, clustered or powerlaw; {} "
                                   "draws its own layouts (choose another distribution, or leave resources_file out)",
                                   scenario.resource_layout->file, asked));
    return;
  }
  switch (distribution) {
    case Distribution::uniform: check_basic_feasible(scenario, BasicDistribution::uniform, asked); return;
    case Distribution::clustered: check_basic_feasible(scenario, BasicDistribution::clustered, asked); return;
    case Distribution::powerlaw: check_basic_feasible(scenario, BasicDistribution::powerlaw, asked); return;
    case Distribution::jumble:
    case Distribution::mystery:
      for (const auto basic : {BasicDistribution::uniform, BasicDistribution::clustered, BasicDistribution::powerlaw})
        check_basic_feasible(scenario, basic, asked);
      return;
  }
}

void place_resources(ResourceField& field, int count, BasicDistribution distribution, const Scenario& scenario,
                     Random& random) {
  const Region region{scenario.half_size() - scenario.resource_wall_margin, scenario.nest_clearance};
  std::vector<int> piles;
  switch (distribution) {
    case BasicDistribution::uniform: piles.assign(static_cast<std::size_t>(count), 1); break;
    case BasicDistribution::clustered: piles = cluster_sizes(count, scenario.clusters); break;
    case BasicDistribution::powerlaw: piles = powerlaw_pile_sizes(count); break;
  }
  // Every resource keeps the minimum spacing from every other, including
  // those of other piles, so piles may touch (CPFA-ARGoS's rule).
  const double clearance = scenario.resource_spacing * (1.0 - 1e-9);
  std::vector<double> dx, dy;
  for (const int size : piles)
    if (size > 0) place_pile(field, size, region, scenario.pile_grid, clearance, random, dx, dy);
}

BasicDistribution place_start_resources(ResourceField& field, Distribution distribution, const Scenario& scenario,
                                        Random& random) {
  BasicDistribution basic = BasicDistribution::uniform;
  switch (distribution) {
    case Distribution::uniform: basic = BasicDistribution::uniform; break;
    case Distribution::clustered: basic = BasicDistribution::clustered; break;
    case Distribution::powerlaw: basic = BasicDistribution::powerlaw; break;
    case Distribution::jumble:
    case Distribution::mystery:
      if (scenario.resource_layout)
        throw std::invalid_argument(fmt::format("resources_file: {} draws its own layouts", distribution_name(distribution)));
      basic = static_cast<BasicDistribution>(random.below(3));
      break;
  }
  if (const auto& layout = scenario.resource_layout) {
    for (int i = 0; i < layout->count(); ++i)
      field.add(layout->x[static_cast<std::size_t>(i)], layout->y[static_cast<std::size_t>(i)]);
    return basic;
  }
  place_resources(field, scenario.resources, basic, scenario, random);
  return basic;
}

}  // namespace forage::sim
