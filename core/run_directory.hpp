#pragma once
// What every run directory (evolve, calibrate, compare, reproduce) shares
// about its life; docs/outputs.md "Run directory states" is the description.
//
// A directory is "not started" when it does not exist or holds nothing but
// what a command writes before its first checkpoint (the lock, its start-up
// files such as config.yaml, and temporary files of writes a kill or a full
// disk interrupted): the same command then starts it (again) from scratch.
#include <initializer_list>
#include <string>
#include <string_view>

namespace forage {

// True when `directory` is absent or holds only the lock, `*.tmp.PID` files
// and entries named in `startup_files`. Throws InputError when it exists and
// is not a directory.
bool holds_only_startup_files(const std::string& directory, std::initializer_list<std::string_view> startup_files);

// True for NAME.tmp.DIGITS, the temporary file write_file_atomically writes
// beside NAME.
bool is_temporary_file_name(std::string_view file_name);

// Removes, in `directory` only (not below it), the `*.tmp.PID` files of
// processes that are no longer running on this host; returns how many. Called
// by RunLock once it holds the directory.
int remove_stale_temporary_files(const std::string& directory);

}  // namespace forage
