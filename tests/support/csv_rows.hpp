#pragma once
// forage's CSV outputs as the tests read them, with the library's own reader
// (core/csv): the rows without the provenance comments, and a history.csv
// without its wall-clock columns, the only ones that differ between two runs
// that must agree (threads, ranks, a resume).
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/csv.hpp"

namespace forage::test_support {

// Every line that is not a comment, split at its commas (the header first).
inline std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& line : csv_lines(text)) rows.push_back(csv_fields(line));
  return rows;
}

// A history.csv's rows without evaluations_per_second and wall_seconds, a line
// a row. Fails the test when the text has no such header, so that two
// unreadable histories never compare equal as two empty strings.
inline std::string history_without_clock(const std::string& history_text) {
  const auto rows = csv_rows(history_text);
  std::vector<bool> keep;
  int clock_columns = 0;
  if (!rows.empty())
    for (const auto& name : rows[0]) {
      const bool clock = name == "evaluations_per_second" || name == "wall_seconds";
      clock_columns += clock ? 1 : 0;
      keep.push_back(!clock);
    }
  if (clock_columns != 2) ADD_FAILURE() << "not a history.csv (no clock columns in its header):\n" << history_text;
  std::string result;
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < row.size(); ++i)
      if (i >= keep.size() || keep[i]) result += row[i] + ",";
    result += "\n";
  }
  return result;
}

}  // namespace forage::test_support
