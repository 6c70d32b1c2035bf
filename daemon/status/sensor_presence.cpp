#include "daemon/status/sensor_presence.hpp"

namespace saloam::status {

PresenceChange SensorPresence::observe(std::int64_t now_ns, std::uint64_t packets_total) {
  if (packets_total != last_count_) {
    last_count_ = packets_total;
    last_packet_ns_ = now_ns;
    ever_seen_ = true;
    if (!present_) {
      present_ = true;
      return PresenceChange::kBack;
    }
    return PresenceChange::kNone;
  }
  if (present_ && now_ns - last_packet_ns_ > timeout_ns_) {
    present_ = false;
    ++losses_;
    return PresenceChange::kLost;
  }
  return PresenceChange::kNone;
}

}  // namespace saloam::status
