#pragma once
// Small text helpers shared by the readers of names and lists.
#include <cctype>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace forage {

inline std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// Without leading and trailing spaces and tabs.
inline std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

// "a, b, c", for messages.
inline std::string joined(const std::vector<std::string>& words) {
  std::string text;
  for (const auto& word : words) text += (text.empty() ? "" : ", ") + word;
  return text;
}

// `text` with every control byte written as an escape ("\\n", "\\x1b"), so a
// value read from a file can neither start a line of its own nor drive a
// terminal when it is echoed in a comment line or a message; with
// `keep_line_breaks`, '\\n' and '\\t' stay (a message of several lines).
inline std::string visible_controls(std::string_view text, bool keep_line_breaks = false) {
  std::string visible;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (keep_line_breaks && (byte == '\n' || byte == '\t')) {
      visible += c;
    } else if (byte == '\n') {
      visible += "\\n";
    } else if (byte < 0x20 || byte == 0x7f) {
      char escape[5];
      std::snprintf(escape, sizeof escape, "\\x%02x", byte);
      visible += escape;
    } else {
      visible += c;
    }
  }
  return visible;
}

}  // namespace forage
