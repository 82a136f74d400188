#include "core/csv.hpp"

#include "core/atomic_file.hpp"

namespace forage {

std::vector<std::string> csv_fields(std::string_view line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (std::size_t comma = line.find(','); comma != std::string_view::npos; comma = line.find(',', start)) {
    fields.emplace_back(line.substr(start, comma - start));
    start = comma + 1;
  }
  fields.emplace_back(line.substr(start));
  return fields;
}

std::vector<std::string> csv_lines(std::string_view text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    const std::string_view line = text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
    if (!line.empty() && line.front() != '#') lines.emplace_back(line);
    start = end == std::string_view::npos ? text.size() : end + 1;
  }
  return lines;
}

namespace {
constexpr std::string_view kRowsHashMark = "# rows ";
}  // namespace

std::string with_rows_hash(const std::string& text) {
  return text + std::string(kRowsHashMark) + content_hash(text) + "\n";
}

RowsHash check_rows_hash(const std::string& text, std::string* body) {
  if (body) *body = text;
  std::string line_start(1, '\n');
  line_start += kRowsHashMark;
  const std::size_t mark = text.rfind(line_start);
  if (mark == std::string::npos || text.back() != '\n' || text.find('\n', mark + 1) != text.size() - 1)
    return RowsHash::missing;
  const std::string rows = text.substr(0, mark + 1);
  const std::string recorded = text.substr(mark + 1 + kRowsHashMark.size());
  if (body) *body = rows;
  return recorded == content_hash(rows) + "\n" ? RowsHash::matches : RowsHash::differs;
}

}  // namespace forage
