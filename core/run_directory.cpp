#include "core/run_directory.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <filesystem>

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "core/run_lock.hpp"

namespace forage {

namespace fs = std::filesystem;

namespace {

// The PID of NAME.tmp.PID, or 0.
long temporary_file_owner(std::string_view file_name) {
  const std::size_t mark = file_name.rfind(".tmp.");
  if (mark == std::string_view::npos || mark == 0) return 0;
  const std::string_view digits = file_name.substr(mark + 5);
  long pid = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), pid);
  if (error != std::errc() || end != digits.data() + digits.size() || pid <= 0) return 0;
  return pid;
}

}  // namespace

bool is_temporary_file_name(std::string_view file_name) { return temporary_file_owner(file_name) != 0; }

bool holds_only_startup_files(const std::string& directory, std::initializer_list<std::string_view> startup_files) {
  std::error_code error;
  if (!fs::exists(fs::symlink_status(directory, error))) return true;
  if (!fs::is_directory(directory, error))
    throw InputError(fmt::format("--out {}: exists and is not a directory", directory));
  for (const auto& entry : fs::directory_iterator(directory, error)) {
    const std::string name = entry.path().filename().string();
    if (name == kRunLockFile || is_temporary_file_name(name)) continue;
    bool known = false;
    for (const auto startup : startup_files) known = known || name == startup;
    if (!known) return false;
  }
  return true;
}

int remove_stale_temporary_files(const std::string& directory) {
  std::error_code error;
  int removed = 0;
  for (const auto& entry : fs::directory_iterator(directory, error)) {
    const long owner = temporary_file_owner(entry.path().filename().string());
    if (owner == 0 || owner == ::getpid() || !entry.is_regular_file(error)) continue;
    // A process of this host that still runs may be writing it (a job array's
    // task appending a record): only a dead writer's file is stale.
    if (::kill(static_cast<pid_t>(owner), 0) == 0 || errno != ESRCH) continue;
    if (fs::remove(entry.path(), error)) ++removed;
  }
  return removed;
}

}  // namespace forage
