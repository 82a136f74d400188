#include "core/names.hpp"

#include <cctype>

#include <fmt/format.h>

namespace forage {

std::string name_problem(std::string_view name) {
  if (name.empty()) return "the name is empty";
  if (name.size() > kMaxNameBytes)
    return fmt::format("the name is {} bytes long; at most {} are allowed", name.size(), kMaxNameBytes);
  for (std::size_t i = 0; i < name.size(); ++i) {
    const auto c = static_cast<unsigned char>(name[i]);
    if (c < 0x20 || c > 0x7e)
      return fmt::format("byte {} of the name is {:#04x}, not a printable character (letters, digits, punctuation "
                         "and spaces only)",
                         i + 1, c);
  }
  return "";
}

std::string file_name_problem(std::string_view name) {
  if (std::string problem = name_problem(name); !problem.empty()) return problem;
  if (name.front() == '.' || name.front() == '-')
    return fmt::format("the name starts with '{}'; it becomes a file name", name.front());
  for (const char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '+' || c == '-'))
      return fmt::format("the name holds '{}'; use letters, digits and _ . + - only (it becomes a file name)", c);
  return "";
}

}  // namespace forage
