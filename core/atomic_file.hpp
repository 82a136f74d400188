#pragma once
// Writing result files so a crash or kill -9 never leaves a half-written one:
// write a temporary file beside the target, fsync it, rename it over the
// target, fsync the directory.
#include <string>
#include <string_view>

namespace forage {

// Throws std::runtime_error (naming the path and errno text) on failure.
void write_file_atomically(const std::string& path, std::string_view contents);

// The whole file as bytes; throws InputError when it cannot be read.
std::string read_whole_file(const std::string& path);

}  // namespace forage
