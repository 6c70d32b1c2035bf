#include "daemon/supervisor/systemd_notifier.hpp"

#include <systemd/sd-daemon.h>

#include <cstdlib>

namespace saloam::supervisor {

SystemdNotifier::SystemdNotifier() {
  enabled_ = std::getenv("NOTIFY_SOCKET") != nullptr;
  std::uint64_t usec = 0;
  // > 0: WATCHDOG_USEC is set and WATCHDOG_PID (if set) is this process.
  if (sd_watchdog_enabled(0, &usec) > 0 && usec > 0) watchdog_ns_ = static_cast<std::int64_t>(usec) * 1000;
}

void SystemdNotifier::send(const std::string& message) {
  if (enabled_) (void)sd_notify(0, message.c_str());  // a datagram; never blocks for long
}

void SystemdNotifier::ready(const std::string& status) {
  if (ready_) return;
  ready_ = true;
  send("READY=1\nSTATUS=" + status);
}

void SystemdNotifier::status(const std::string& status) { send("STATUS=" + status); }

void SystemdNotifier::stopping(const std::string& status) {
  stopping_ = true;
  send("STOPPING=1\nSTATUS=" + status);
}

bool SystemdNotifier::watchdog(std::int64_t monotonic_now_ns, bool healthy) {
  if (watchdog_ns_ == 0 || !healthy || stopping_) return false;  // no ping after STOPPING=1
  if (pinged_ && monotonic_now_ns - last_ping_ns_ < watchdog_ns_ / 2) return false;
  send("WATCHDOG=1");
  pinged_ = true;
  last_ping_ns_ = monotonic_now_ns;
  ++pings_;
  return true;
}

}  // namespace saloam::supervisor
