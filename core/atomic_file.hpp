#pragma once
// Writing result files so a crash or kill -9 never leaves a half-written one:
// write a temporary file beside the target, fsync it, rename it over the
// target, fsync the directory.
#include <cstdint>
#include <string>
#include <string_view>

namespace forage {

// A path that is not a regular file is never replaced: through a symbolic
// link the file it points at is replaced (the link stays), and a device or a
// pipe (/dev/stdout, a FIFO) is written into directly.
// Throws std::runtime_error (naming the path and errno text) on failure.
void write_file_atomically(const std::string& path, std::string_view contents);

// Refuses (InputError) an output file whose directory does not exist, or
// that is itself a directory, before any work is done; `option` names the
// argument in the error.
void check_output_path(const std::string& path, const std::string& option);
// `target` as a file in `directory` names it: relative, with symbolic links
// resolved on both sides (a file beside it is its bare name, however either
// path was reached), or absolute when no relative path exists.
std::string path_relative_to(const std::string& target, const std::string& directory);
// The same for an output directory: its parent must exist.
void check_output_directory(const std::string& path, const std::string& option);

// "xxh64:" and 16 hex digits: the XXH64 hash of `bytes` (recorded beside the
// strategy files an output was made from).
std::string content_hash(std::string_view bytes);

// The most any input file may hold unless a caller says otherwise: large enough
// for the checkpoint of a population of millions, small enough that a wrong
// path (a device, a disk image) is refused rather than read into memory.
inline constexpr std::int64_t kMaxInputFileBytes = std::int64_t{4} << 30;
// The most a YAML file a person edits may hold.
inline constexpr std::int64_t kMaxYamlFileBytes = std::int64_t{1} << 20;

// The whole file as bytes. Throws InputError when it does not exist, cannot be
// read, is not a regular file (a directory, FIFO or device: never opened for
// reading, so a FIFO cannot block) or holds more than `max_bytes`.
std::string read_whole_file(const std::string& path, std::int64_t max_bytes = kMaxInputFileBytes);

}  // namespace forage
