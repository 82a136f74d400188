#pragma once
// NLopt's global optimisers as baselines for the GA (`forage evolve
// --optimizer nlopt:GN_ESCH|nlopt:GN_CRS2_LM|nlopt:GN_ISRES`).
//
// What is comparable with a GA run of the same settings:
// - the budget: population x generations genome evaluations (NLopt maxeval),
//   each genome scored on `trials` trial seeds, the same fitness (mean
//   resources delivered), the same bounds;
// - the noise model: evaluations are grouped into blocks of `population`
//   consecutive evaluations (a "generation"), every genome of a block sees the
//   same trial seeds and seeds are fresh for every block (drawn from the same
//   kind of stream as the GA's), as the GA does per generation;
// - the history: one row per block, same columns as the GA's.
// What is not: NLopt evaluates one genome at a time, so only a genome's
// trials run in parallel (trials / threads busy workers, not the whole batch);
// NLopt's internal state cannot be saved, so these runs cannot be resumed
// (the checkpoint is written for `forage export` and is refused by resume);
// the optimisers' own population sizes are set to the GA's population where
// NLopt allows (CRS2 needs at least genes + 1).
#include <functional>
#include <string>

#include "ga/algorithm.hpp"
#include "ga/problem.hpp"

namespace forage::evaluators {

// `algorithm` is "GN_ESCH", "GN_CRS2_LM" or "GN_ISRES". `state` arrives as
// GaState::start(settings, context) and leaves with one history row per
// block, population = the last block, best so far. `after_block` is called
// after every block; returning false stops the run (StopReason::requested).
ga::StopReason run_nlopt_baseline(const std::string& algorithm, ga::Problem& problem, ga::GaState& state,
                                  const std::function<bool(const ga::GaState&)>& after_block);

}  // namespace forage::evaluators
