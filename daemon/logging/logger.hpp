#pragma once
// The process logger: spdlog's asynchronous logger with the overrun_oldest policy (a full
// queue drops its oldest message; the caller never waits), one worker thread writing to the
// journal (when stderr is the journal stream, with proper priorities) or to stderr.
// Only non-hot threads log: hot threads use EventQueue.

#include <cstdint>
#include <memory>
#include <string>

#include <spdlog/logger.h>

namespace saloam::logging {

struct LoggerConfig {
  std::string level = "info";          ///< trace, debug, info, warn, error
  std::uint32_t queue_messages = 8192; ///< async queue length, messages
  std::string name = "saloamd";        ///< journal SYSLOG_IDENTIFIER / line prefix
};

/// Creates the async logger and makes it spdlog's default. Call once, before any thread starts.
std::shared_ptr<spdlog::logger> start_logger(const LoggerConfig& config);
/// Flushes and stops the async worker (at exit).
void stop_logger();
/// Messages the async queue dropped so far (overrun_oldest).
std::uint64_t dropped_log_messages();
/// True when stderr is connected to the journal ($JOURNAL_STREAM names its device and inode).
bool stderr_is_journal();

}  // namespace saloam::logging
