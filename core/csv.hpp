#pragma once
// Reading forage's own CSV files back (history, re-scoring, finished trials,
// the study's records, the ARGoS reference): forage never writes a comma or a
// line break inside a field, so there is no quoting to undo; a line starting
// with `#` is a comment (the provenance lines every output file begins with).
#include <string>
#include <string_view>
#include <vector>

namespace forage {

// The fields of one line: every comma splits, and empty fields are kept,
// a trailing one included ("a,,b," has four fields).
std::vector<std::string> csv_fields(std::string_view line);

// The lines of a CSV text that are neither empty nor comments, in order,
// without their line breaks.
std::vector<std::string> csv_lines(std::string_view text);

// Files only forage writes and reads back (finished_trials.csv, rescored.csv,
// the study's stages.csv and sessions.csv) end with a comment line
// "# rows xxh64:HEX", the hash of every byte before it, so an edit or a damaged
// block is noticed when the file is read back.
std::string with_rows_hash(const std::string& text);

enum class RowsHash { matches, missing, differs };
// Whether `text` ends with its rows hash line and the hash matches; `body` (if
// given) is set to the text before that line (the whole text when missing).
RowsHash check_rows_hash(const std::string& text, std::string* body = nullptr);

}  // namespace forage
