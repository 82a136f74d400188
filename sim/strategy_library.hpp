#pragma once
// Finding strategies the way every command does: a strategy is given as a
// file, as a directory (every strategy file in it), or as a name looked up in
// the strategy library (params/ unless FORAGE_PARAMS says otherwise).
//
// Names match the library's file names without `.yaml`, ignoring case
// (`adma`, `ADMA` and `Adma` all find adma.yaml); an exact spelling wins over
// a case-insensitive one. A file or directory that exists is taken as such
// before any name lookup, so `./CPFA_u.yaml` and `runs/x/best.yaml` mean
// those files. A sub-directory of the library that holds strategy files is a
// sub-library: `evolved` names all of params/evolved/, `evolved/CPFA_u` a
// name in it. A strategy is labelled by its file's `name:`; in a list, one
// found through a sub-library's name is labelled with that name in front
// (`evolved/CPFA_u`), so the evolved and the published sets, which share
// their names, can be compared in one run.
#include <string>
#include <vector>

#include "sim/strategy.hpp"

namespace forage::sim {

// One strategy file as found: where it is, what it holds, and the content
// hash of every file it was read from (an ADMA file and its two CPFA files).
struct FoundStrategy {
  std::string path;
  StrategyFile file;
  std::vector<std::string> files;   // path of every file read, the strategy's own first
  std::vector<std::string> hashes;  // content_hash of each, same order
};

// One strategy file read and hashed: what find_strategies gives for a file.
FoundStrategy load_found_strategy(const std::string& path);

// The strategy files `spec` stands for: one for a file or a name, every
// `*.yaml` strategy file (sorted by file name) for a directory. InputError
// naming `option` for a name that matches nothing (with a "did you mean"),
// a name that matches two files, or a directory without strategy files.
std::vector<FoundStrategy> find_strategies(const std::string& spec, const std::string& library,
                                           const std::string& option);

// Exactly one strategy: a directory holding more than one is an InputError
// that says the command takes one strategy.
FoundStrategy find_strategy(const std::string& spec, const std::string& library, const std::string& option);

// Every strategy of a comma-separated list of specs, in order, each labelled
// by its `name:`, with the sub-library's name in front when the spec named a
// sub-library (`evolved`, `evolved/CPFA_u`). Two strategies with the same
// label are an InputError naming both files; so is an empty item.
std::vector<FoundStrategy> find_strategy_list(const std::string& list, const std::string& library,
                                              const std::string& option);

// The strategy library: FORAGE_PARAMS, or the shipped params/ directory.
std::string params_directory();

// One strategy given as a file, a name in params_directory() or a directory
// holding exactly one strategy file (find_strategy); `option` names the
// argument in errors (a command-line option, a Python argument).
FoundStrategy find_strategy_option(const std::string& spec, const std::string& option = "strategy");
// Every strategy a file, name or directory stands for (find_strategies).
std::vector<FoundStrategy> find_strategies_option(const std::string& spec, const std::string& option = "strategy");

// The strategy files in `library` that a name can find (file names without
// `.yaml`, sorted).
std::vector<std::string> library_names(const std::string& library);

}  // namespace forage::sim
