#pragma once
// The per-generation history as CSV: generation, best, mean, sd, diversity,
// evaluations, evaluations_per_second, wall_seconds, then one column per gene
// holding the generation's best genome. Numbers are written in shortest
// round-trip form, so the CSV reproduces the values exactly.
#include <string>
#include <vector>

#include "ga/algorithm.hpp"

namespace forage::ga {

//
// `generation` is 1-based in the file (the first generation is 1), as in
// every message forage prints. `extra` columns (a caller's, for example
// re-scored fitness) go after the fixed ones and before the genes; each holds
// one cell per row (an empty cell: no value).
struct ExtraColumn {
  std::string name;
  std::vector<std::string> cells;
};
std::string history_csv(const std::vector<HistoryRow>& history, const std::vector<std::string>& gene_names,
                        const std::vector<ExtraColumn>& extra = {});
// Written atomically; throws std::runtime_error when the file cannot be written.
void write_history_csv(const std::string& path, const std::vector<HistoryRow>& history,
                       const std::vector<std::string>& gene_names, const std::vector<ExtraColumn>& extra = {});

}  // namespace forage::ga
