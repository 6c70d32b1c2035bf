#pragma once
// Repeated warnings: the first is logged, then at most one per interval, which says how many
// were held back since the previous one.

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>

namespace saloam::logging {

class RateLimiter {
 public:
  explicit RateLimiter(std::int64_t interval_ns) : interval_ns_(interval_ns) {}

  /// nullopt: stay quiet; otherwise log, appending " (N more since the last)" when N > 0.
  std::optional<std::uint64_t> admit(const std::string& key, std::int64_t now_ns);

 private:
  struct State {
    std::int64_t last_ns = 0;
    std::uint64_t suppressed = 0;
  };
  std::int64_t interval_ns_;
  std::unordered_map<std::string, State> states_;
};

/// " (12 more in the last 10 s)" or "".
std::string suppressed_suffix(std::uint64_t suppressed);

}  // namespace saloam::logging
