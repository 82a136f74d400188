#pragma once
// What the tests that drive the forage binary share: a path of their own per
// test process, running forage to its end, starting it in the background and
// killing it at a chosen moment. FORAGE_BINARY comes from tests/CMakeLists.txt;
// FORAGE_TEST_BINARY, when set, names another forage to drive instead (an
// older build, to see a test fail on the code it was written against).
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>

#include "core/atomic_file.hpp"

namespace forage::test_support {

namespace fs = std::filesystem;

// TMP/forage_TEST_PID, TEST being the test executable: no two test processes
// (ctest -j) share it.
inline fs::path process_directory() {
  return fs::temp_directory_path() /
         (std::string("forage_") + program_invocation_short_name + "_" + std::to_string(::getpid()));
}

// process_directory()/NAME, removed if it was there, its parent created.
inline fs::path scratch(const std::string& name) {
  const fs::path path = process_directory() / name;
  fs::remove_all(path);
  fs::create_directories(path.parent_path());
  return path;
}

inline std::string forage_binary() {
  const char* other = std::getenv("FORAGE_TEST_BINARY");
  return other && *other ? other : FORAGE_BINARY;
}

struct Result {
  int status = -1;     // exit status; 128 + N when ended by signal N (as the shell says), -1 if it did not run
  std::string output;  // stdout and stderr
};

// The status a shell gives for a wait status (std::system's, pclose's): the exit status, 128 + N for signal
// N, -1 if the command did not run.
inline int shell_status(int raw) {
  if (raw == -1) return -1;
  return WIFSIGNALED(raw) ? 128 + WTERMSIG(raw) : WEXITSTATUS(raw);
}

// Runs COMMAND through the shell to its end, its standard error with its output.
inline Result run_shell(const std::string& command) {
  Result result;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return {-1, "(popen failed: " + std::string(std::strerror(errno)) + ")"};
  char buffer[4096];
  for (std::size_t count; (count = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) result.output.append(buffer, count);
  const int raw = ::pclose(pipe);
  result.status = shell_status(raw);
  if (raw == -1) result.output += "\n(pclose failed: " + std::string(std::strerror(errno)) + ")";
  if (raw != -1 && WIFSIGNALED(raw)) result.output += "\n(ended by signal " + std::to_string(WTERMSIG(raw)) + ")";
  return result;
}

// Runs `forage ARGUMENTS` (through the shell, so redirections work) to its end.
inline Result forage(const std::string& arguments) {
  fs::create_directories(process_directory());
  const fs::path log = process_directory() / "last_command.log";
  const std::string command = forage_binary() + " " + arguments + " > " + log.string() + " 2>&1";
  return {shell_status(std::system(command.c_str())), read_whole_file(log.string())};
}

// Runs `forage ARGUMENTS` in DIRECTORY to its end (relative paths in ARGUMENTS are DIRECTORY's).
inline Result forage_in(const std::string& arguments, const fs::path& directory) {
  return run_shell("cd " + directory.string() + " && " + forage_binary() + " " + arguments);
}

// Starts `forage ARGUMENTS` with its output in LOG and returns at once; the
// pid is forage's own (exec), so signals sent to it reach forage.
inline pid_t spawn(const std::string& arguments, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string command = "exec " + forage_binary() + " " + arguments + " > " + log.string() + " 2>&1";
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

// Starts forage, waits until `ready` holds (or five minutes pass), then kill -9s
// it. Returns whether it was killed (false: it finished first).
inline bool kill_when(const std::string& arguments, const std::function<bool()>& ready) {
  const pid_t pid = spawn(arguments, "/dev/null");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  int raw = 0;
  while (::waitpid(pid, &raw, WNOHANG) == 0) {
    if (ready() || std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &raw, 0);
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

}  // namespace forage::test_support
