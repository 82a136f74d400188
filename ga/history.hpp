#pragma once
// The per-generation history as CSV: generation, best, mean, sd, diversity,
// evaluations, evaluations_per_second, wall_seconds, then one column per gene
// holding the generation's best genome. Numbers are written in shortest
// round-trip form, so the CSV reproduces the values exactly.
#include <string>
#include <vector>

#include "ga/algorithm.hpp"

namespace forage::ga {

std::string history_csv(const std::vector<HistoryRow>& history, const std::vector<std::string>& gene_names);
// Written atomically; throws std::runtime_error when the file cannot be written.
void write_history_csv(const std::string& path, const std::vector<HistoryRow>& history,
                       const std::vector<std::string>& gene_names);

}  // namespace forage::ga
