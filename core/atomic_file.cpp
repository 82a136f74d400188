#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <xxhash.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <utility>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "core/input_error.hpp"

namespace forage {

static std::runtime_error system_error(const std::string& what, const std::string& path) {
  return std::runtime_error(fmt::format("{}: {}: {}", path, what, std::strerror(errno)));
}

namespace {

void write_all(int descriptor, std::string_view contents, const std::string& path) {
  std::size_t written = 0;
  while (written < contents.size()) {
    const ssize_t result = ::write(descriptor, contents.data() + written, contents.size() - written);
    if (result < 0) {
      if (errno == EINTR) continue;
      throw system_error("cannot write", path);
    }
    written += static_cast<std::size_t>(result);
  }
}

// A device or a pipe: written into, never renamed over.
void write_into_special(const std::string& path, std::string_view contents) {
  const int descriptor = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (descriptor < 0) throw system_error("cannot open for writing", path);
  try {
    write_all(descriptor, contents, path);
  } catch (...) {
    ::close(descriptor);
    throw;
  }
  ::close(descriptor);
}

// The fault-injection hook of the run-directory tests (docs/outputs.md, "Run
// directory states"): FORAGE_FAIL_AT_CREATE=N makes the Nth file this process
// writes fail after its temporary file is written and before it is renamed
// into place: by SIGKILL (a kill -9 at that point), or with ":full" appended
// as a full disk does (ENOSPC, the temporary file removed).
enum class Fault { none, kill, full };

Fault fault_for_this_write() {
  static const std::pair<long, Fault> setting = [] {
    const char* text = std::getenv("FORAGE_FAIL_AT_CREATE");
    if (text == nullptr || *text == '\0') return std::pair<long, Fault>{0, Fault::none};
    char* end = nullptr;
    const long n = std::strtol(text, &end, 10);
    const std::string rest = end;
    if (n <= 0 || (rest != "" && rest != ":full"))
      throw std::runtime_error(fmt::format("FORAGE_FAIL_AT_CREATE={}: expected N or N:full with N >= 1", text));
    return std::pair<long, Fault>{n, rest.empty() ? Fault::kill : Fault::full};
  }();
  static long writes = 0;
  return setting.second != Fault::none && ++writes == setting.first ? setting.second : Fault::none;
}

}  // namespace

std::string path_relative_to(const std::string& target, const std::string& directory) {
  std::error_code error;
  const auto relative = std::filesystem::relative(std::filesystem::absolute(target), std::filesystem::absolute(directory),
                                                  error);
  return error || relative.empty() ? std::filesystem::absolute(target).lexically_normal().string() : relative.string();
}

void check_output_directory(const std::string& path, const std::string& option) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw InputError(option + " " + path + ": the directory " + parent.string() + " does not exist");
}

void check_output_path(const std::string& path, const std::string& option) {
  check_output_directory(path, option);
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    throw InputError(option + " " + path + ": is a directory, not a file; nothing was run (give a file name)");
}

std::string content_hash(std::string_view bytes) {
  return fmt::format("xxh64:{:016x}", XXH64(bytes.data(), bytes.size(), 0));
}

void write_file_atomically(const std::string& given_path, std::string_view contents) {
  std::string path = given_path;
  struct stat status {};
  if (::stat(path.c_str(), &status) == 0) {  // follows links
    if (S_ISDIR(status.st_mode)) throw std::runtime_error(fmt::format("{}: is a directory, not a file", path));
    if (!S_ISREG(status.st_mode)) {
      write_into_special(path, contents);  // a device or a pipe, also through a link (/dev/stdout)
      return;
    }
    struct stat link {};
    if (::lstat(path.c_str(), &link) == 0 && S_ISLNK(link.st_mode)) {
      // A link to a regular file: replace the file, keep the link.
      std::error_code error;
      const auto resolved = std::filesystem::canonical(path, error);
      if (error) throw std::runtime_error(fmt::format("{}: cannot resolve the link: {}", path, error.message()));
      path = resolved.string();
    }
  }
  const std::filesystem::path target(path);
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  const int descriptor = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (descriptor < 0) throw system_error("cannot create", temporary);
  try {
    write_all(descriptor, contents, temporary);
    const Fault fault = fault_for_this_write();
    if (fault == Fault::kill) ::raise(SIGKILL);
    if (fault == Fault::full) {
      errno = ENOSPC;
      throw system_error("cannot write", temporary);
    }
  } catch (...) {
    ::close(descriptor);
    ::unlink(temporary.c_str());
    throw;
  }
  if (::fsync(descriptor) != 0 || ::close(descriptor) != 0) {
    ::unlink(temporary.c_str());
    throw system_error("cannot flush", temporary);
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    ::unlink(temporary.c_str());
    throw system_error("cannot rename into place", path);
  }
  const std::string directory = target.has_parent_path() ? target.parent_path().string() : ".";
  const int directory_descriptor = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (directory_descriptor >= 0) {
    ::fsync(directory_descriptor);
    ::close(directory_descriptor);
  }
}

std::string read_whole_file(const std::string& path, std::int64_t max_bytes) {
  // Look before opening: open() itself blocks on a FIFO with no writer.
  struct stat status {};
  if (::stat(path.c_str(), &status) != 0)
    throw InputError(fmt::format("{}: cannot open the file ({})", path,
                                 errno == ENOENT ? "no such file" : std::strerror(errno)));
  if (!S_ISREG(status.st_mode))
    throw InputError(fmt::format("{}: not a regular file ({}); expected a file", path,
                                 S_ISDIR(status.st_mode) ? "a directory" : "a device, FIFO or socket"));
  const int descriptor = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (descriptor < 0) throw InputError(fmt::format("{}: cannot open the file ({})", path, std::strerror(errno)));
  // Check again on what was opened (the path may have been swapped meanwhile).
  if (::fstat(descriptor, &status) != 0 || !S_ISREG(status.st_mode)) {
    ::close(descriptor);
    throw InputError(fmt::format("{}: not a regular file; expected a file", path));
  }
  const auto too_large = [&] {
    ::close(descriptor);
    return InputError(fmt::format("{}: the file is larger than {} bytes, more than any forage input holds (wrong file?)",
                                  path, max_bytes));
  };
  if (status.st_size > max_bytes) throw too_large();
  std::string contents;
  char buffer[65536];
  while (true) {
    const ssize_t count = ::read(descriptor, buffer, sizeof buffer);
    if (count < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(descriptor);
      throw InputError(fmt::format("{}: cannot read the file ({})", path, reason));
    }
    if (count == 0) break;
    contents.append(buffer, static_cast<std::size_t>(count));
    if (static_cast<std::int64_t>(contents.size()) > max_bytes) throw too_large();  // it grew while read
  }
  ::close(descriptor);
  return contents;
}

}  // namespace forage
