#pragma once
// Sensor present or lost: lost after `timeout` without a packet, present again with the next
// packet. Fed by the supervisor with the receiver's packet count at every tick, so the
// decision is at most one tick late.

#include <cstdint>

namespace saloam::status {

enum class PresenceChange : std::uint8_t { kNone, kLost, kBack };

class SensorPresence {
 public:
  explicit SensorPresence(std::int64_t timeout_ns) : timeout_ns_(timeout_ns) {}

  /// `packets_total`: packets received so far (monotonic). Returns the transition, if any.
  /// The sensor counts as absent until the first packet (no kLost before it was ever seen).
  PresenceChange observe(std::int64_t now_ns, std::uint64_t packets_total);

  bool present() const { return present_; }
  bool ever_seen() const { return ever_seen_; }
  std::uint64_t losses() const { return losses_; }

 private:
  std::int64_t timeout_ns_;
  std::uint64_t last_count_ = 0;
  std::int64_t last_packet_ns_ = 0;
  bool present_ = false;
  bool ever_seen_ = false;
  std::uint64_t losses_ = 0;
};

}  // namespace saloam::status
