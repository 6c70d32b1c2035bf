#include "drivers/source/pacer.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <thread>

#include <fmt/format.h>

namespace saloam::source {
namespace {

class SteadyClock final : public Clock {
 public:
  std::int64_t now_ns() override {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  void sleep_until_ns(std::int64_t wake_ns) override {
    std::this_thread::sleep_until(std::chrono::steady_clock::time_point(std::chrono::nanoseconds(wake_ns)));
  }
};

}  // namespace

Clock& steady_clock() {
  static SteadyClock clock;
  return clock;
}

std::optional<ReplayRate> ReplayRate::parse(std::string_view text) {
  if (text == "max") return max();
  if (text == "capture") return capture();
  double factor = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), factor);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(factor) || factor <= 0.0) {
    return std::nullopt;
  }
  return ReplayRate{factor};
}

std::string ReplayRate::to_string() const {
  if (!paced()) return "max";
  if (factor == 1.0) return "capture";
  return fmt::format("{}x", factor);
}

std::int64_t Pacer::due_ns(std::int64_t capture_ns) {
  if (!base_) base_ = Base{capture_ns, clock_->now_ns()};
  if (!rate_.paced()) return base_->wall_ns;
  // Frames stamped before the base (a capture out of time order) are due at once. A tiny
  // factor can stretch a gap beyond int64 (converting that is undefined): it saturates at a
  // far future that still leaves room for the wall time added to it.
  constexpr double kFarFutureNs = 4e18;  // 127 years
  const double offset_ns = static_cast<double>(capture_ns - base_->capture_ns) / rate_.factor;
  return base_->wall_ns + static_cast<std::int64_t>(std::clamp(offset_ns, 0.0, kFarFutureNs));
}

bool Pacer::wait(std::int64_t capture_ns, std::chrono::nanoseconds timeout) {
  const std::int64_t due = due_ns(capture_ns);
  if (!rate_.paced()) return true;
  const std::int64_t now = clock_->now_ns();
  if (due <= now) return true;
  // Compared as a difference: now + timeout would overflow for an unbounded timeout.
  if (timeout.count() < due - now) {
    clock_->sleep_until_ns(now + timeout.count());
    return false;
  }
  clock_->sleep_until_ns(due);
  return true;
}

}  // namespace saloam::source
