#include "core/build_info.hpp"

namespace forage {

namespace {

std::string& stored() {
  static std::string text;
  return text;
}

}  // namespace

std::string shell_quoted(const std::string& word) {
  if (!word.empty() && word.find_first_of(" \t\n'\"\\$`*?;&|<>(){}[]#~!") == std::string::npos) return word;
  std::string text = "'";
  for (const char c : word) text += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return text + "'";
}

void set_command_line(int argc, char** argv) {
  std::string text;
  for (int i = 0; i < argc; ++i) text += (i == 0 ? "" : " ") + shell_quoted(i == 0 ? std::string("forage") : argv[i]);
  stored() = text;
}

const std::string& command_line() { return stored(); }

}  // namespace forage
