#include "experiments/study_records.hpp"

#include <algorithm>
#include <string_view>

#include <fmt/format.h>

#include "core/csv.hpp"
#include "core/input_error.hpp"

namespace forage::experiments {

namespace {

bool printable(std::string_view text) {
  return std::all_of(text.begin(), text.end(), [](char c) { return c >= 0x20 && c < 0x7f; });
}

}  // namespace

std::vector<std::vector<std::string>> parse_record_rows(const std::string& text, const std::string& source,
                                                        const std::string& header) {
  std::string body;
  const RowsHash hash = check_rows_hash(text, &body);
  if (hash == RowsHash::differs)
    throw_input_error(source, static_cast<int>(std::count(body.begin(), body.end(), '\n')) + 1,
                      "the study's records do not match their hash: the file was edited or damaged (remove it to "
                      "go on without its records)");
  const auto lines = csv_lines(body);
  if (lines.empty() || lines.front() != header)
    throw_input_error(source, 1, fmt::format("expected the header '{}'", header));
  const std::size_t columns = csv_fields(header).size();
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    auto cells = csv_fields(lines[i]);
    const auto fits_a_table = [](const std::string& cell) { return printable(cell) && cell.find('|') == std::string::npos; };
    if (cells.size() != columns || !std::all_of(cells.begin(), cells.end(), fits_a_table))
      throw_input_error(source, static_cast<int>(i) + 1,
                        fmt::format("expected {} cells of printable characters (no '|'): the file was edited or "
                                    "damaged (remove it to go on without its records)",
                                    columns));
    rows.push_back(std::move(cells));
  }
  return rows;
}

const std::string& check_study_settings(const std::string& text, const std::string& source) {
  int number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    ++number;
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view line(text.data() + start, end - start);
    if (!printable(line) || (!line.empty() && line.front() != '#' && line.find(": ") == std::string_view::npos))
      throw_input_error(source, number, "expected a comment or a 'key: value' line of the study's settings (the file "
                                        "was edited or damaged)");
    start = end + 1;
  }
  return text;
}

}  // namespace forage::experiments
