// saloamd's memory lock: done with an unlimited RLIMIT_MEMLOCK (the unit's LimitMEMLOCK=infinity),
// refused with a reason under a finite limit without CAP_IPC_LOCK (where a locked process
// would later have allocations refused). Each case runs in a child process: the lock is for life.

#include <gtest/gtest.h>

#include <linux/capability.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "daemon/app/memory_lock.hpp"

namespace saloam::app {
namespace {

// kB of locked memory in this process (/proc/self/status VmLck).
long locked_kb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmLck:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

// Runs `child` in a forked process; its return value is the exit status.
template <typename F>
int in_child(F child) {
  const pid_t pid = fork();
  if (pid == 0) _exit(child());
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100;
}

bool drop_ipc_lock_capability() {
  __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
  __user_cap_data_struct data[_LINUX_CAPABILITY_U32S_3]{};
  if (syscall(SYS_capget, &header, data) != 0) return false;
  data[CAP_IPC_LOCK / 32].effective &= ~(1U << (CAP_IPC_LOCK % 32));
  return syscall(SYS_capset, &header, data) == 0;
}

bool has_ipc_lock_capability() {
  __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
  __user_cap_data_struct data[_LINUX_CAPABILITY_U32S_3]{};
  return syscall(SYS_capget, &header, data) == 0 && (data[CAP_IPC_LOCK / 32].effective & (1U << (CAP_IPC_LOCK % 32)));
}

constexpr int kCannotSetUp = 77;

TEST(MemoryLock, LocksWithAnUnlimitedLimitOrTheCapability) {
  const int status = in_child([] {
    const rlimit unlimited{RLIM_INFINITY, RLIM_INFINITY};
    if (setrlimit(RLIMIT_MEMLOCK, &unlimited) != 0 && !has_ipc_lock_capability()) return kCannotSetUp;
    const MemoryLock lock = lock_memory();
    if (!lock.locked) return 3;
    return locked_kb() > 1000 ? 0 : 4;  // the binary, its libraries and the heap so far
  });
  if (status == kCannotSetUp) GTEST_SKIP() << "neither an unlimited RLIMIT_MEMLOCK nor CAP_IPC_LOCK here";
  EXPECT_EQ(status, 0);
}

TEST(MemoryLock, RefusesUnderAFiniteLimitWithoutTheCapability) {
  EXPECT_EQ(in_child([] {
              const rlimit small{64 * 1024, 64 * 1024};
              if (setrlimit(RLIMIT_MEMLOCK, &small) != 0) return 2;
              if (geteuid() == 0 && !drop_ipc_lock_capability()) return 3;
              const MemoryLock lock = lock_memory();
              if (lock.locked || locked_kb() != 0) return 4;
              return lock.message.find("RLIMIT_MEMLOCK is 64 kB") != std::string::npos ? 0 : 5;
            }),
            0);
}

}  // namespace
}  // namespace saloam::app
