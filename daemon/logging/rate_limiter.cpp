#include "daemon/logging/rate_limiter.hpp"

#include <fmt/format.h>

namespace saloam::logging {

std::optional<std::uint64_t> RateLimiter::admit(const std::string& key, std::int64_t now_ns) {
  auto [it, first] = states_.try_emplace(key);
  State& state = it->second;
  if (!first && now_ns - state.last_ns < interval_ns_) {
    ++state.suppressed;
    return std::nullopt;
  }
  const std::uint64_t suppressed = state.suppressed;
  state.last_ns = now_ns;
  state.suppressed = 0;
  return suppressed;
}

std::string suppressed_suffix(std::uint64_t suppressed) {
  return suppressed == 0 ? std::string() : fmt::format(" ({} more like it since the last report)", suppressed);
}

}  // namespace saloam::logging
