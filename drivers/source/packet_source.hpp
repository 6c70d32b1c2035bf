#pragma once
// The one interface of every packet source (pcap replay, live UDP): the daemon, the pump and
// the tools read Velodyne packets through it without knowing where they come from.

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include "drivers/velodyne/raw_packet.hpp"

namespace saloam::source {

enum class ReadResult {
  kPacket,  ///< `packet` holds the next datagram
  kNoData,  ///< nothing arrived within the timeout (the caller may check for shutdown)
  kEnd,     ///< the source is exhausted (end of a pcap); it will not deliver again
};

/// A fatal source error (unreadable file, socket failure). The message names the file or
/// socket, and for pcaps the frame number.
class SourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The longest wait a read() honours: a day. Unbounded requests (milliseconds::max()) are cut
/// to it before any conversion to nanoseconds, which would overflow.
inline constexpr std::chrono::milliseconds kMaxReadTimeout = std::chrono::hours(24);
inline std::chrono::milliseconds bounded_timeout(std::chrono::milliseconds timeout) {
  return std::min(timeout, kMaxReadTimeout);
}

/// Sources count every frame/datagram they see into the PacketCounters they were given:
/// received = delivered + not_udp + foreign_source.
class PacketSource {
 public:
  virtual ~PacketSource() = default;
  /// Delivers the next data packet, waiting at most `timeout` (a longer timeout than
  /// kMaxReadTimeout waits that long). Throws SourceError. One thread only; never allocates.
  virtual ReadResult read(velodyne::RawPacket& packet, std::chrono::milliseconds timeout) = 0;
  /// "pcap FILE" / "udp ADDR:PORT", for logs.
  virtual std::string describe() const = 0;
  /// Once read() has returned kEnd: why the source ended before its end ("frame N: reason",
  /// for a pcap whose records cannot be read past frame N), or empty when it ended cleanly.
  virtual std::string cut_short() const { return {}; }
};

}  // namespace saloam::source
