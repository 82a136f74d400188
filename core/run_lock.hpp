#pragma once
// One process at a time in a run directory (evolve, resume, compare).
//
// DIR/.forage.lock is locked with flock(2) while a command writes into DIR and
// holds the holder's pid, host and command. A second process is refused
// (InputError, exit 2) with the holder named. The kernel drops the lock when
// its holder dies, even by kill -9, so a lock left behind is noticed (the
// file still names a holder but nobody holds it) and taken over. The file is
// emptied, never removed, on release: removing it would let two processes
// lock two different files of the same name.
#include <string>

namespace forage {

inline constexpr const char* kRunLockFile = ".forage.lock";

class RunLock {
 public:
  // Locks `directory` (created first when `create`; otherwise it must exist).
  // `command` is recorded for whoever is refused. Throws InputError when
  // another process holds it.
  RunLock(const std::string& directory, const std::string& command, bool create);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

  // "pid 123 on host h (forage evolve ...)" of a dead holder whose lock was
  // taken over, or empty.
  const std::string& taken_over_from() const { return taken_over_from_; }

 private:
  int descriptor_ = -1;
  std::string taken_over_from_;
};

}  // namespace forage
