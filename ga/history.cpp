#include "ga/history.hpp"

#include <fmt/format.h>

#include "core/atomic_file.hpp"

namespace forage::ga {

// Gene names are quoted only when CSV needs it.
static std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

std::string history_csv(const std::vector<HistoryRow>& history, const std::vector<std::string>& gene_names,
                        const std::vector<ExtraColumn>& extra) {
  std::string csv = "generation,best,mean,sd,diversity,evaluations,evaluations_per_second,wall_seconds";
  for (const auto& column : extra) {
    csv += ',';
    csv += csv_field(column.name);
  }
  for (const auto& name : gene_names) {
    csv += ',';
    csv += csv_field(name);
  }
  csv += '\n';
  for (std::size_t r = 0; r < history.size(); ++r) {
    const HistoryRow& row = history[r];
    csv += fmt::format("{},{},{},{},{},{},{},{}", row.generation + 1, row.best, row.mean, row.sd, row.diversity,
                       row.evaluations, row.evaluations_per_second, row.wall_seconds);
    for (const auto& column : extra) {
      csv += ',';
      if (r < column.cells.size()) csv += csv_field(column.cells[r]);
    }
    for (Eigen::Index g = 0; g < row.best_genome.size(); ++g) csv += fmt::format(",{}", row.best_genome(g));
    csv += '\n';
  }
  return csv;
}

void write_history_csv(const std::string& path, const std::vector<HistoryRow>& history,
                       const std::vector<std::string>& gene_names, const std::vector<ExtraColumn>& extra) {
  write_file_atomically(path, history_csv(history, gene_names, extra));
}

}  // namespace forage::ga
