#pragma once
// The specialists' runs of a calibration's re-scoring and validation, kept in
// a directory so calibrations that would run them on the same seeds run them
// once. Every calibration of one forage adma-study library has the same
// specialists, scenario, GA seed and validation runs, so its re-scoring block
// (derive_seed(GA seed, kValidationStream)) is the same for each of them; the
// study keeps one such directory per library (DIR/specialists/L/).
//
// A block is one file, DIR/<hash of its key>.csv: '#' lines with the key (the
// scenario, the specialists and their content hashes, the distributions, the
// seed and the runs), then one row per specialist, distribution and run with
// the resources it delivered, then the rows hash (core/csv.hpp). The
// simulation is deterministic, so a stored block is what running it again
// would give; a file that does not match its key or its hash is refused
// (InputError naming the file and line), never used.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/scenario.hpp"
#include "sim/strategy_library.hpp"

namespace forage::experiments {

// delivered[k][d][r]: specialist k, distribution d, run r.
using SpecialistDelivered = std::vector<std::vector<std::vector<int>>>;

struct SpecialistBlock {
  const sim::Scenario* scenario = nullptr;
  const std::vector<sim::FoundStrategy>* specialists = nullptr;
  std::vector<sim::Distribution> distributions;
  std::uint64_t seed = 0;
  int runs = 0;
};

class SharedSpecialistRuns {
 public:
  explicit SharedSpecialistRuns(std::string directory) : directory_(std::move(directory)) {}
  // The block's runs when a file holds them.
  std::optional<SpecialistDelivered> find(const SpecialistBlock& block) const;
  // Writes the block's file (atomically; the directory is created).
  void store(const SpecialistBlock& block, const SpecialistDelivered& delivered) const;
  // DIR/<hash of the key>.csv
  std::string path_of(const SpecialistBlock& block) const;

 private:
  std::string directory_;
};

}  // namespace forage::experiments
