#pragma once
// Locks the process's memory (mlockall, current and future pages), the usual set-up of a
// real-time process: every page is populated when it is mapped, in bulk, instead of being
// faulted in one by one on a hot thread's first touch (the first scans after start, 30-40 ms
// of latency on the 2-core vehicle computer), and none is ever paged out.

#include <string>

namespace saloam::app {

struct MemoryLock {
  bool locked = false;
  std::string message;  ///< for the log: what was done, or why not
};

/// Locks only where nothing can fail later: with CAP_IPC_LOCK or an unlimited RLIMIT_MEMLOCK
/// (the unit's LimitMEMLOCK=infinity). Under a finite limit a locked process would have its
/// allocations refused once it grew past it, so it stays unlocked and says so.
MemoryLock lock_memory();

}  // namespace saloam::app
