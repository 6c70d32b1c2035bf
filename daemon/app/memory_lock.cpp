#include "daemon/app/memory_lock.hpp"

#include <linux/capability.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

#include <fmt/format.h>

namespace saloam::app {
namespace {

bool has_ipc_lock_capability() {
  __user_cap_header_struct header{};
  header.version = _LINUX_CAPABILITY_VERSION_3;
  header.pid = 0;
  __user_cap_data_struct data[_LINUX_CAPABILITY_U32S_3]{};
  if (syscall(SYS_capget, &header, data) != 0) return false;
  return (data[CAP_IPC_LOCK / 32].effective & (1U << (CAP_IPC_LOCK % 32))) != 0;
}

}  // namespace

MemoryLock lock_memory() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  // The sanitizers' shadow memory is terabytes of address space: locking it cannot work.
  return {false, "memory not locked: a sanitizer build"};
#endif
  rlimit limit{};
  getrlimit(RLIMIT_MEMLOCK, &limit);
  const bool unlimited = limit.rlim_cur == RLIM_INFINITY;
  if (!unlimited && !has_ipc_lock_capability()) {
    return {false, fmt::format("memory not locked: RLIMIT_MEMLOCK is {} kB and there is no CAP_IPC_LOCK (the unit "
                               "sets LimitMEMLOCK=infinity); the first scans take page faults",
                               limit.rlim_cur / 1024)};
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    return {false, fmt::format("memory not locked: mlockall: {}", std::strerror(errno))};
  }
  return {true, "memory locked (mlockall): pages are populated when mapped, never faulted in on a hot thread"};
}

}  // namespace saloam::app
