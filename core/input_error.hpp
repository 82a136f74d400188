#pragma once
// Errors in what a person gave forage: a file, a --set, an option value.
//
// Every such error names where the bad input is (file and line, or the
// command-line option) and what was expected. The command line maps it to
// exit status 2 before anything is written.
#include <stdexcept>
#include <string>

namespace forage {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// "FILE:LINE: WHAT" (line is 1-based; 0 leaves it out).
[[noreturn]] void throw_input_error(const std::string& source, int line, const std::string& what);

// The closest of `candidates` to `word` by edit distance, or "" when none is close.
std::string closest_match(const std::string& word, const std::string* candidates, std::size_t count);

}  // namespace forage
