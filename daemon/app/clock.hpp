#pragma once
// The two clocks of the daemon: CLOCK_REALTIME for stamps that leave the process (packet
// receive times, latency, datagrams), CLOCK_MONOTONIC for intervals (rates, timeouts).

#include <time.h>

#include <cstdint>

namespace saloam::app {

inline std::int64_t clock_ns(clockid_t clock) {
  timespec ts{};
  ::clock_gettime(clock, &ts);
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}
inline std::int64_t realtime_ns() { return clock_ns(CLOCK_REALTIME); }
inline std::int64_t monotonic_ns() { return clock_ns(CLOCK_MONOTONIC); }

}  // namespace saloam::app
