#pragma once
// Writing result files so a crash or kill -9 never leaves a half-written one:
// write a temporary file beside the target, fsync it, rename it over the
// target, fsync the directory.
#include <string>
#include <string_view>

namespace forage {

// A path that is not a regular file is never replaced: through a symbolic
// link the file it points at is replaced (the link stays), and a device or a
// pipe (/dev/stdout, a FIFO) is written into directly.
// Throws std::runtime_error (naming the path and errno text) on failure.
void write_file_atomically(const std::string& path, std::string_view contents);

// "xxh64:" and 16 hex digits: the XXH64 hash of `bytes` (recorded beside the
// strategy files an output was made from).
std::string content_hash(std::string_view bytes);

// The whole file as bytes; throws InputError when it cannot be read.
std::string read_whole_file(const std::string& path);

}  // namespace forage
