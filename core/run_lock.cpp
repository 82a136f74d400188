#include "core/run_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "core/run_directory.hpp"

namespace forage {

namespace {

std::string read_descriptor(int descriptor) {
  std::string text;
  char buffer[1024];
  ::lseek(descriptor, 0, SEEK_SET);
  for (ssize_t count; (count = ::read(descriptor, buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(count));
  while (!text.empty() && (text.back() == '\n' || text.back() == '\0')) text.pop_back();
  return text;
}

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown host";
  return name;
}

}  // namespace

RunLock::RunLock(const std::string& directory, const std::string& command, bool create) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (create && !fs::is_directory(directory, error)) {
    fs::create_directories(directory, error);
    if (error && !fs::is_directory(directory))  // say why: permission, a read-only file system, a file in the way
      throw InputError(fmt::format("{}: cannot create the directory ({})", directory, error.message()));
  }
  if (!fs::is_directory(directory, error))
    throw InputError(fmt::format("{}: {}", directory, fs::exists(directory, error) ? "exists and is not a directory"
                                                                                   : "no such directory"));
  const std::string path = (fs::path(directory) / kRunLockFile).string();
  // Never through a link: a link planted where the lock belongs would have
  // its target truncated. O_EXCL does not fit: the file outlives its holders.
  descriptor_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
  if (descriptor_ < 0 && errno == ELOOP)
    throw InputError(fmt::format("{}: is a symbolic link, not forage's lock file; nothing was changed (remove the "
                                 "link)",
                                 path));
  if (descriptor_ < 0)
    throw std::runtime_error(fmt::format("{}: cannot create the lock file: {}", path, std::strerror(errno)));
  struct stat status {};
  if (::fstat(descriptor_, &status) != 0 || !S_ISREG(status.st_mode)) {
    ::close(descriptor_);
    descriptor_ = -1;
    throw InputError(fmt::format("{}: is not a regular file, not forage's lock file; nothing was changed", path));
  }
  if (::flock(descriptor_, LOCK_EX | LOCK_NB) != 0) {
    const int reason = errno;
    const std::string holder = read_descriptor(descriptor_);
    ::close(descriptor_);
    descriptor_ = -1;
    if (reason != EWOULDBLOCK)
      throw std::runtime_error(fmt::format("{}: cannot lock: {}", path, std::strerror(reason)));
    throw InputError(fmt::format("{}: in use by another forage process ({}); nothing was changed. Wait for it to "
                                 "finish or stop it, or use another directory",
                                 directory, holder.empty() ? "it has not said who it is yet" : holder));
  }
  taken_over_from_ = read_descriptor(descriptor_);
  if (!taken_over_from_.empty())  // its holder died without releasing it (kill -9, a crash, a lost node)
    fmt::print(stderr, "forage: note: took over the lock of {}, which is no longer running\n", taken_over_from_);
  const std::string me = fmt::format("pid {} on host {} ({})\n", ::getpid(), host_name(), command);
  if (::ftruncate(descriptor_, 0) != 0 || ::pwrite(descriptor_, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size()))
    throw std::runtime_error(fmt::format("{}: cannot write the lock file: {}", path, std::strerror(errno)));
  remove_stale_temporary_files(directory);  // left by a kill or a full disk; only this holder writes here now
}

RunLock::~RunLock() {
  if (descriptor_ < 0) return;
  [[maybe_unused]] const int ignored = ::ftruncate(descriptor_, 0);  // released: it names nobody
  ::close(descriptor_);  // drops the flock
}

}  // namespace forage
