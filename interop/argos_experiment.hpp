#pragma once
// The ARGoS 3 experiment file (.argos XML) for a forage scenario, strategy and
// distribution: the cross-check against CPFA-ARGoS and DDSA-ARGoS
// (tools/argos/, docs/fidelity.md). A pure function: the same inputs give the
// same text, and nothing of ARGoS is needed to make it.
//
// What is written, and from which setting, is listed in docs/fidelity.md
// ("How a forage scenario becomes an ARGoS experiment"). In short: the arena,
// the robots and their start grid, the resources and their layout, the nest,
// ticks per second and duration come from the scenario; the CPFA parameters
// from the strategy (omega converted to degrees, which CPFA-ARGoS's XML
// takes); the tolerances the plugins need but forage does not model are the
// values of the lab's own experiment files.
#include <cstdint>
#include <string>

#include "sim/scenario.hpp"
#include "sim/strategy.hpp"

namespace forage::interop {

struct ArgosExperimentOptions {
  std::uint64_t seed = 1;  // ARGoS's random_seed (1 and up: 0 makes ARGoS pick one from the clock)
  // Directory holding libCPFA_controller/libCPFA_loop_functions (CPFA) or
  // libDSA_controller/libDSA_loop_functions (DDSA). Empty: the lab's relative
  // path (build/source/CPFA or build/source/DSA, from the plugin's source root).
  std::string library_directory;
  // DDSA-ARGoS only meets its 1 cm arrival tolerance at 32 ticks per second
  // (at 16 it overshoots every corner and collects nothing), and the lab's
  // experiment files use a searcher gap of 0.18 m.
  int ddsa_ticks_per_second = 32;
  double ddsa_searcher_gap = 0.18;
  // One line saying what made the file (forage version, commit, command);
  // written as the file's first comment.
  std::string generated_by;
};

// The XML text. Throws InputError (naming the setting) for what the ARGoS
// plugins cannot express: ADMA, the jumble and mystery distributions, and
// settings the plugins hard-code (CPFA-ARGoS's nest radius of 0.25 m,
// DDSA-ARGoS's resource radius of 0.05 m and 4 clusters, both plugins' pile
// grid of 3 resource radii, the foot-bot's radius of 0.085 m), and CPFA
// clusters that do not split the resources evenly (CPFA-ARGoS places equal
// rectangular clusters).
std::string argos_experiment_xml(const sim::Scenario& scenario, const sim::StrategyFile& strategy,
                                 sim::Distribution distribution, const ArgosExperimentOptions& options);

// CPFA-ARGoS's cluster sides (ClusterWidthX, ClusterLengthY) for `per_cluster`
// resources: the factor pair closest to a square, the longer side along y
// (320 -> 16 x 20).
struct ClusterSides {
  int width_x = 0;
  int length_y = 0;
};
ClusterSides cpfa_cluster_sides(int per_cluster);

// DDSA-ARGoS's NumberOfSpirals: the circuits after which the innermost
// robot's spiral (robot 1) has passed the arena's edge, so every robot's
// spiral covers the arena, as forage's does before its robots stop.
int ddsa_spiral_circuits(int robots, double gap, double half_size);

}  // namespace forage::interop
