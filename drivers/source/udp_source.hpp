#pragma once
// Live Velodyne packets from a UDP socket: recvmmsg batches straight into preallocated
// RawPackets, kernel receive timestamps (SO_TIMESTAMPNS), kernel drop count (SO_RXQ_OVFL),
// an explicit receive buffer, a source-address filter and an optional multicast join.

#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/uio.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "drivers/source/ipv4.hpp"
#include "drivers/source/packet_source.hpp"
#include "drivers/velodyne/packet_counters.hpp"

namespace saloam::source {

struct UdpSourceConfig {
  std::string bind_address = "0.0.0.0";         ///< local IPv4 address to bind (or the multicast group)
  std::uint16_t port = velodyne::kDefaultDataPort;  ///< local UDP port; 0 = any free port (tests)
  std::optional<std::uint32_t> source_ipv4{};   ///< accept only this sender (host order); else foreign_source
  std::uint16_t source_port = 0;                ///< accept only this sender port; 0 = any
  std::string multicast_group{};                ///< join this IPv4 group (IP_ADD_MEMBERSHIP); empty = none
  std::string multicast_interface = "0.0.0.0";  ///< address of the local interface to join on
  int receive_buffer_bytes = 8 << 20;           ///< SO_RCVBUF request, bytes (~1 s of HDL-64E S2 traffic)
  bool force_receive_buffer = true;             ///< try SO_RCVBUFFORCE first (works with CAP_NET_ADMIN)
  std::size_t batch_size = 32;                  ///< datagrams per recvmmsg call
  bool reuse_address = false;                   ///< SO_REUSEADDR, for several listeners of one group
};

/// What the kernel made of the SO_RCVBUF request.
struct ReceiveBuffer {
  int requested_bytes = 0;
  int granted_bytes = 0;   ///< getsockopt(SO_RCVBUF): the kernel reports twice the usable size
  long rmem_max_bytes = -1;  ///< net.core.rmem_max, -1 if unreadable
  bool forced = false;     ///< set with SO_RCVBUFFORCE (CAP_NET_ADMIN), which ignores rmem_max
  bool clamped = false;    ///< granted < 2 * requested: the kernel capped the request
};

/// Thread-confined: read from the source's thread, or after it stopped.
struct UdpStats {
  std::uint64_t datagrams = 0;        ///< datagrams received (also PacketCounters::received)
  std::uint64_t delivered = 0;        ///< datagrams handed out
  std::uint64_t batches = 0;          ///< recvmmsg calls that returned data
  std::uint64_t largest_batch = 0;    ///< most datagrams one recvmmsg returned
  std::uint64_t oversize = 0;         ///< datagrams longer than kPacketBytes (MSG_TRUNC)
  std::uint64_t software_stamps = 0;  ///< datagrams without a kernel stamp (clock_gettime used)
  std::uint64_t kernel_drops = 0;     ///< datagrams the kernel dropped on a full buffer (SO_RXQ_OVFL)
};

class UdpSource final : public PacketSource {
 public:
  /// Opens, configures and binds the socket. Throws SourceError naming the address and the
  /// failing call. A clamped receive buffer is not an error: it is logged as a warning and
  /// reported by receive_buffer().
  UdpSource(UdpSourceConfig config, velodyne::PacketCounters& counters);
  ~UdpSource() override;
  UdpSource(const UdpSource&) = delete;
  UdpSource& operator=(const UdpSource&) = delete;

  ReadResult read(velodyne::RawPacket& packet, std::chrono::milliseconds timeout) override;
  std::string describe() const override;

  /// The bound address (the port the kernel chose when config.port was 0).
  UdpEndpoint local_endpoint() const { return local_; }
  const ReceiveBuffer& receive_buffer() const { return receive_buffer_; }
  /// The warning logged at construction ("" if none).
  const std::string& warning() const { return warning_; }
  const UdpStats& stats() const { return stats_; }

 private:
  // Options, bind and multicast join of the new socket; throws SourceError.
  void configure_socket(std::uint32_t bind_ipv4, const ip_mreq& membership);
  void set_receive_buffer();
  // Waits until readable or `deadline_ns` (CLOCK_MONOTONIC); false on timeout.
  bool wait_readable(std::int64_t deadline_ns);
  // One recvmmsg into the batch; false if nothing was there.
  bool receive_batch();
  bool accepted(const velodyne::RawPacket& packet) const;

  UdpSourceConfig config_;
  velodyne::PacketCounters* counters_;
  int fd_ = -1;
  UdpEndpoint local_;
  ReceiveBuffer receive_buffer_;
  std::string warning_;
  UdpStats stats_;
  // recvmmsg state, allocated once.
  std::vector<velodyne::RawPacket> batch_;
  std::vector<mmsghdr> messages_;
  std::vector<iovec> iovecs_;
  std::vector<sockaddr_in> senders_;
  struct Control;
  std::vector<Control> controls_;
  std::size_t filled_ = 0;
  std::size_t next_ = 0;
  std::uint64_t sequence_ = 0;
};

}  // namespace saloam::source
