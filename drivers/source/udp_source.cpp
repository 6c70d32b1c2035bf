#include "drivers/source/udp_source.hpp"

#include <arpa/inet.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

namespace saloam::source {

// Room for a struct timespec (SCM_TIMESTAMPNS) and a uint32 (SO_RXQ_OVFL).
struct UdpSource::Control {
  alignas(cmsghdr) unsigned char bytes[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
};

namespace {

std::int64_t clock_ns(clockid_t clock) {
  timespec now{};
  ::clock_gettime(clock, &now);
  return std::int64_t{now.tv_sec} * 1'000'000'000 + now.tv_nsec;
}

long read_rmem_max() {
  std::ifstream in("/proc/sys/net/core/rmem_max");
  long value = -1;
  if (!(in >> value)) return -1;
  return value;
}

std::uint32_t parse_address(const std::string& text, const char* what) {
  const auto address = parse_ipv4(text);
  if (!address) throw SourceError(fmt::format("udp source: {} '{}' is not an IPv4 address", what, text));
  return *address;
}

}  // namespace

UdpSource::UdpSource(UdpSourceConfig config, velodyne::PacketCounters& counters)
    : config_(std::move(config)), counters_(&counters) {
  if (config_.batch_size == 0 || config_.batch_size > 1024) {
    throw SourceError(fmt::format("udp source: batch_size {} is not in 1..1024", config_.batch_size));
  }
  if (config_.receive_buffer_bytes <= 0) {
    throw SourceError(fmt::format("udp source: receive_buffer_bytes {} must be positive", config_.receive_buffer_bytes));
  }
  // Every address is parsed before the socket exists, so that a bad one leaks nothing.
  const std::uint32_t bind_ipv4 = parse_address(config_.bind_address, "bind_address");
  ip_mreq membership{};
  if (!config_.multicast_group.empty()) {
    membership.imr_multiaddr.s_addr = htonl(parse_address(config_.multicast_group, "multicast_group"));
    membership.imr_interface.s_addr = htonl(parse_address(config_.multicast_interface, "multicast_interface"));
  }
  local_ = {bind_ipv4, config_.port};
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) throw SourceError(fmt::format("{}: socket: {}", describe(), std::strerror(errno)));
  try {
    configure_socket(bind_ipv4, membership);
  } catch (...) {
    // The destructor does not run for a constructor that throws.
    ::close(fd_);
    fd_ = -1;
    throw;
  }

  const std::size_t n = config_.batch_size;
  batch_.resize(n);
  messages_.resize(n);
  iovecs_.resize(n);
  senders_.resize(n);
  controls_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    iovecs_[i] = {batch_[i].payload.data(), batch_[i].payload.size()};
    msghdr& header = messages_[i].msg_hdr;
    header.msg_iov = &iovecs_[i];
    header.msg_iovlen = 1;
  }
}

void UdpSource::configure_socket(std::uint32_t bind_ipv4, const ip_mreq& membership) {
  auto fail = [&](const std::string& call) {
    throw SourceError(fmt::format("{}: {}: {}", describe(), call, std::strerror(errno)));
  };
  const int one = 1;
  if (config_.reuse_address && ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0) {
    fail("setsockopt(SO_REUSEADDR)");
  }
  set_receive_buffer();  // before bind: no datagram ever waits in a default-sized buffer
  // Kernel receive stamps are optional: without them read() stamps with clock_gettime.
  if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) != 0) {
    spdlog::warn("{}: SO_TIMESTAMPNS unavailable ({}): host stamps taken after recvmmsg", describe(), std::strerror(errno));
  }
  (void)::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one);  // drop counter, best effort

  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(config_.port);
  address.sin_addr.s_addr = htonl(bind_ipv4);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) fail("bind");
  socklen_t length = sizeof address;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &length) != 0) fail("getsockname");
  local_.port = ntohs(address.sin_port);
  if (receive_buffer_.clamped) {
    const ReceiveBuffer& rb = receive_buffer_;
    warning_ = fmt::format(
        "{}: receive buffer clamped: asked for {} bytes, the kernel granted {} (it doubles requests and caps them "
        "at net.core.rmem_max = {}); raise it with `sysctl -w net.core.rmem_max={}` or run with CAP_NET_ADMIN",
        describe(), rb.requested_bytes, rb.granted_bytes, rb.rmem_max_bytes, rb.requested_bytes);
    spdlog::warn("{}", warning_);
  }
  if (!config_.multicast_group.empty() &&
      ::setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &membership, sizeof membership) != 0) {
    fail(fmt::format("IP_ADD_MEMBERSHIP {} on interface {}", config_.multicast_group, config_.multicast_interface));
  }
}

UdpSource::~UdpSource() {
  if (fd_ >= 0) ::close(fd_);
}

void UdpSource::set_receive_buffer() {
  ReceiveBuffer& rb = receive_buffer_;
  rb.requested_bytes = config_.receive_buffer_bytes;
  rb.rmem_max_bytes = read_rmem_max();
  // SO_RCVBUFFORCE ignores rmem_max but needs CAP_NET_ADMIN; without it, plain SO_RCVBUF.
  rb.forced = config_.force_receive_buffer &&
              ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &rb.requested_bytes, sizeof rb.requested_bytes) == 0;
  if (!rb.forced &&
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rb.requested_bytes, sizeof rb.requested_bytes) != 0) {
    throw SourceError(fmt::format("{}: setsockopt(SO_RCVBUF, {}): {}", describe(), rb.requested_bytes, std::strerror(errno)));
  }
  socklen_t size = sizeof rb.granted_bytes;
  if (::getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rb.granted_bytes, &size) != 0) {
    throw SourceError(fmt::format("{}: getsockopt(SO_RCVBUF): {}", describe(), std::strerror(errno)));
  }
  // The kernel doubles the request (its bookkeeping overhead) and caps SO_RCVBUF at rmem_max.
  rb.clamped = static_cast<long long>(rb.granted_bytes) < 2LL * rb.requested_bytes;
}

std::string UdpSource::describe() const {
  std::string out = fmt::format("udp {}", format_endpoint(local_));
  if (!config_.multicast_group.empty()) out += fmt::format(" (group {} on {})", config_.multicast_group, config_.multicast_interface);
  return out;
}

bool UdpSource::wait_readable(std::int64_t deadline_ns) {
  for (;;) {
    const std::int64_t left_ns = deadline_ns - clock_ns(CLOCK_MONOTONIC);
    const int timeout_ms = left_ns <= 0 ? 0 : static_cast<int>((left_ns + 999'999) / 1'000'000);
    pollfd descriptor{fd_, POLLIN, 0};
    const int rc = ::poll(&descriptor, 1, timeout_ms);
    if (rc > 0) return true;
    if (rc == 0) return false;
    if (errno != EINTR) throw SourceError(fmt::format("{}: poll: {}", describe(), std::strerror(errno)));
  }
}

bool UdpSource::receive_batch() {
  const std::size_t n = batch_.size();
  for (std::size_t i = 0; i < n; ++i) {
    msghdr& header = messages_[i].msg_hdr;
    header.msg_name = &senders_[i];
    header.msg_namelen = sizeof(sockaddr_in);
    header.msg_control = controls_[i].bytes;
    header.msg_controllen = sizeof controls_[i].bytes;
    header.msg_flags = 0;
  }
  // MSG_TRUNC: msg_len is the datagram's real length even when it did not fit.
  const int received = ::recvmmsg(fd_, messages_.data(), static_cast<unsigned>(n), MSG_DONTWAIT | MSG_TRUNC, nullptr);
  if (received < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return false;
    throw SourceError(fmt::format("{}: recvmmsg: {}", describe(), std::strerror(errno)));
  }
  if (received == 0) return false;
  std::int64_t software_stamp_ns = 0;
  for (int i = 0; i < received; ++i) {
    velodyne::RawPacket& packet = batch_[static_cast<std::size_t>(i)];
    const msghdr& header = messages_[static_cast<std::size_t>(i)].msg_hdr;
    packet.size = messages_[static_cast<std::size_t>(i)].msg_len;
    if (packet.size < velodyne::kPacketBytes) {
      std::memset(packet.payload.data() + packet.size, 0, velodyne::kPacketBytes - packet.size);
    }
    if ((header.msg_flags & MSG_TRUNC) != 0) ++stats_.oversize;
    packet.source_ipv4 = ntohl(senders_[static_cast<std::size_t>(i)].sin_addr.s_addr);
    packet.source_port = ntohs(senders_[static_cast<std::size_t>(i)].sin_port);
    packet.index = ++sequence_;
    packet.host_stamp_ns = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&header); c != nullptr; c = CMSG_NXTHDR(const_cast<msghdr*>(&header), c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec stamp{};
        std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
        packet.host_stamp_ns = std::int64_t{stamp.tv_sec} * 1'000'000'000 + stamp.tv_nsec;
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
        stats_.kernel_drops = drops;  // cumulative since the socket was opened
        // One writer (this thread); the status thread reads it.
        counters_->kernel_drops.store(drops, std::memory_order_relaxed);
      }
    }
    if (packet.host_stamp_ns == 0) {
      if (software_stamp_ns == 0) software_stamp_ns = clock_ns(CLOCK_REALTIME);
      packet.host_stamp_ns = software_stamp_ns;
      ++stats_.software_stamps;
    }
    velodyne::PacketCounters::bump(counters_->received);
  }
  stats_.datagrams += static_cast<std::uint64_t>(received);
  ++stats_.batches;
  stats_.largest_batch = std::max<std::uint64_t>(stats_.largest_batch, static_cast<std::uint64_t>(received));
  filled_ = static_cast<std::size_t>(received);
  next_ = 0;
  return true;
}

bool UdpSource::accepted(const velodyne::RawPacket& packet) const {
  if (config_.source_ipv4 && packet.source_ipv4 != *config_.source_ipv4) return false;
  return config_.source_port == 0 || packet.source_port == config_.source_port;
}

ReadResult UdpSource::read(velodyne::RawPacket& packet, std::chrono::milliseconds timeout) {
  const std::int64_t deadline_ns =
      clock_ns(CLOCK_MONOTONIC) + std::chrono::duration_cast<std::chrono::nanoseconds>(bounded_timeout(timeout)).count();
  bool attempted = false;
  for (;;) {
    while (next_ < filled_) {
      const velodyne::RawPacket& candidate = batch_[next_++];
      if (!accepted(candidate)) {
        velodyne::PacketCounters::bump(counters_->foreign_source);
        continue;
      }
      packet = candidate;
      ++stats_.delivered;
      return ReadResult::kPacket;
    }
    // A flood of foreign datagrams must not hold the caller past its timeout.
    if (attempted && clock_ns(CLOCK_MONOTONIC) >= deadline_ns) return ReadResult::kNoData;
    attempted = true;
    if (receive_batch()) continue;
    if (!wait_readable(deadline_ns)) return ReadResult::kNoData;
    receive_batch();  // empty after a spurious wake-up: the loop looks again
  }
}

}  // namespace saloam::source
