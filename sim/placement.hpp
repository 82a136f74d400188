#pragma once
// Experiment logic: placing resources by a distribution (docs/model.md section 3).
// Controllers never see this; the world calls it at the start and, for
// jumble, at every re-placement.
#include <vector>

#include "core/random.hpp"
#include "sim/resource_field.hpp"
#include "sim/scenario.hpp"

namespace forage::sim {

// The three distributions resources are actually laid out by.
enum class BasicDistribution { uniform, clustered, powerlaw };
const char* basic_distribution_name(BasicDistribution distribution);

// Pile sizes for the power-law distribution of `total` resources: five tiers
// of piles of 1, 4, 16, 64 and 256 each holding a fifth; what the smaller
// tiers leave goes into the 256-piles, the last one shrunk to fit.
std::vector<int> powerlaw_pile_sizes(int total);
// Sizes of `clusters` clusters holding `total` resources (equal, +-1).
std::vector<int> cluster_sizes(int total, int clusters);

// Throws InputError, naming the settings, when `distribution`'s resources
// cannot be laid out under the spacing rules (jumble and mystery: any of the
// three basic ones), so a run is refused at once instead of failing after
// thousands of placement attempts: a pile wider than the placement area, or
// resources needing more of the free ground than random placement was
// measured to reach (placement.cpp gives the figures).
// With a resources_file the layout was checked when it was read, and only
// the distributions that place once are accepted: jumble and mystery draw
// their layouts, so they are refused (InputError).
void check_placement_feasible(const Scenario& scenario, Distribution distribution);

// Adds `count` resources laid out by `distribution`. Throws std::runtime_error
// when the arena cannot hold them under the spacing rules.
void place_resources(ResourceField& field, int count, BasicDistribution distribution, const Scenario& scenario,
                     Random& random);

// The start layout of a trial of `distribution`: the scenario's
// resources_file when it has one (its resources in the file's order, no
// random draw), otherwise `distribution`'s placement. Returns the basic
// distribution it stands for (for jumble and mystery, the one drawn).
// jumble and mystery with a resources_file are std::invalid_argument
// (check_placement_feasible refuses them first).
BasicDistribution place_start_resources(ResourceField& field, Distribution distribution, const Scenario& scenario,
                                        Random& random);

}  // namespace forage::sim
