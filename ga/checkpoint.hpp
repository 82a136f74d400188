#pragma once
// Checkpoints: the whole GaState as bytes, so a resumed run continues to
// exactly the result of an uninterrupted one.
//
// Layout (all integers little-endian, doubles as their IEEE-754 bits):
//   magic "FORAGEGA" (8 bytes) | format version (u32) | payload size (u64) |
//   payload | XXH64 checksum (seed 0) of everything before it (u64).
// The payload holds the GA settings as canonical text, the context, gene
// names, counters, RNG state, population (genomes, fitness, trial scores,
// step sizes, trial counts), trial seeds, history, best so far and an external
// optimiser's state. Loading checks the checksum first and
// then every length against the bytes present, so garbage is refused with an
// InputError and never read out of bounds.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "ga/algorithm.hpp"

namespace forage::ga {

// Version 2: the checksum is xxHash's XXH64 (version 1 used FNV-1a).
// Version 3: the payload ends with an external optimiser's state (bytes).
// Version 4: the population carries per-individual step sizes and trial counts
// (self-adaptive mutation, accumulated elite scores). Older versions are
// refused with a message saying so: their runs cannot continue exactly.
inline constexpr std::uint32_t checkpoint_format_version = 4;
inline constexpr std::string_view checkpoint_magic{"FORAGEGA", 8};

// XXH64 (seed 0) of the bytes before the trailer, from Debian's libxxhash.
std::uint64_t checkpoint_checksum(std::string_view bytes);

std::string serialise_state(const GaState& state);
// `source` names the bytes in error messages (normally the file's path).
GaState parse_state(std::string_view bytes, const std::string& source);

// Written atomically (temp file, fsync, rename): a kill at any moment leaves
// either the previous checkpoint or the new one.
void save_checkpoint(const std::string& path, const GaState& state);
// Throws forage::InputError naming the file and what is wrong (missing,
// truncated, corrupted, another format version, inconsistent contents).
GaState load_checkpoint(const std::string& path);

struct ConfigChange {
  std::string key;
  std::string before;  // "(absent)" when the key is new
  std::string after;   // "(absent)" when the key was removed
};
// Compares two config texts of "key: value" lines (see config_text()); the
// changes in the order of `before`, then keys only in `after`.
std::vector<ConfigChange> changed_config_keys(const std::string& before, const std::string& after);

}  // namespace forage::ga
