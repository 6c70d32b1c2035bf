#pragma once
// SIGTERM, SIGINT, SIGHUP and SIGUSR1 as a file descriptor (signalfd): blocked in every thread
// (block_daemon_signals before any thread starts, so the threads inherit the mask) and read by
// the supervisor loop with a bounded wait. No handler runs asynchronously.

#include <chrono>
#include <optional>

namespace saloam::app {

enum class DaemonSignal { kStop, kSaveMap };

/// Blocks the daemon's signals in the calling thread (and the threads it starts later).
void block_daemon_signals();

class SignalFd {
 public:
  SignalFd();  ///< throws std::runtime_error
  ~SignalFd();
  SignalFd(const SignalFd&) = delete;
  SignalFd& operator=(const SignalFd&) = delete;

  /// The next signal, waiting at most `timeout`; nullopt if none came. SIGTERM/SIGINT/SIGHUP
  /// mean stop, SIGUSR1 save the map. `name` receives the signal's name.
  std::optional<DaemonSignal> wait(std::chrono::milliseconds timeout, const char** name = nullptr);

 private:
  int fd_ = -1;
};

}  // namespace saloam::app
