#pragma once
// Which forage made an output file: the version and the git commit of the
// source it was built from (written at build time by cmake/build_info.cmake).
#include <string>

namespace forage {

const char* forage_version();  // e.g. "0.1.0"
// The full commit hash, "-dirty" appended when the tree had uncommitted
// changes, or "unknown" when built outside a git checkout.
const char* forage_commit();

// The command line this process was started with, words joined by spaces
// (quoted where a shell would need it); set once by main().
void set_command_line(int argc, char** argv);
// `word` as one shell word: unchanged when it is safe, else in single quotes.
std::string shell_quoted(const std::string& word);
const std::string& command_line();

}  // namespace forage
