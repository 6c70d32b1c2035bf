#pragma once
// The daemon's side of Type=notify: READY=1, STATUS=, WATCHDOG=1 and STOPPING=1 through
// sd_notify (libsystemd). Without NOTIFY_SOCKET (not started by systemd) every call is a
// no-op. The watchdog interval comes from WATCHDOG_USEC (for this process: WATCHDOG_PID);
// pings go out at half of it, and only while the caller says the daemon is healthy.

#include <cstdint>
#include <string>

namespace saloam::supervisor {

class SystemdNotifier {
 public:
  SystemdNotifier();

  bool enabled() const { return enabled_; }                ///< NOTIFY_SOCKET is set
  std::int64_t watchdog_interval_ns() const { return watchdog_ns_; }  ///< 0: no watchdog

  void ready(const std::string& status);
  void status(const std::string& status);
  void stopping(const std::string& status);
  /// Pings if the watchdog is on, `healthy`, not stopping, and half the interval passed since the
  /// last ping.
  /// Returns true if it pinged.
  bool watchdog(std::int64_t monotonic_now_ns, bool healthy);

  std::uint64_t pings() const { return pings_; }
  bool is_ready() const { return ready_; }

 private:
  void send(const std::string& message);
  bool enabled_ = false;
  bool ready_ = false;
  bool stopping_ = false;
  std::int64_t watchdog_ns_ = 0;
  std::int64_t last_ping_ns_ = 0;
  bool pinged_ = false;
  std::uint64_t pings_ = 0;
};

}  // namespace saloam::supervisor
