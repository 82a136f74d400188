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

}  // namespace forage
