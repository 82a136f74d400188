#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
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

void write_file_atomically(const std::string& path, std::string_view contents) {
  const std::filesystem::path target(path);
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  const int descriptor = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (descriptor < 0) throw system_error("cannot create", temporary);
  std::size_t written = 0;
  while (written < contents.size()) {
    const ssize_t result = ::write(descriptor, contents.data() + written, contents.size() - written);
    if (result < 0) {
      if (errno == EINTR) continue;
      ::close(descriptor);
      ::unlink(temporary.c_str());
      throw system_error("cannot write", temporary);
    }
    written += static_cast<std::size_t>(result);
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

std::string read_whole_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(fmt::format("{}: cannot open the file (does it exist?)", path));
  std::stringstream contents;
  contents << file.rdbuf();
  return contents.str();
}

}  // namespace forage
