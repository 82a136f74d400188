#pragma once
// What a name given by a person (a strategy's name, --name) may hold, checked
// before any work: it goes into file names, CSV and YAML provenance lines and
// reports, where a newline, a NUL or a right-to-left mark would break a line or
// mislead a reader, and a file system refuses a component of over 255 bytes.
#include <string>
#include <string_view>

namespace forage {

inline constexpr std::size_t kMaxNameBytes = 100;

// Empty when `name` is 1 to kMaxNameBytes bytes of printable ASCII (space
// included); otherwise what is wrong with it.
std::string name_problem(std::string_view name);

// Empty when `name` is also a safe file name: letters, digits and _ . + -,
// not starting with '.' or '-' (so never ".", ".." or an option like "-rf").
std::string file_name_problem(std::string_view name);

}  // namespace forage
