#include "tools/listen/udp_listener.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>

#include <fmt/format.h>

#include "drivers/udp_pose/pose_datagram.hpp"
#include "drivers/udp_pose/status_report.hpp"

namespace saloam::listen {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

// A bound UDP socket (joined to `group` when given); -1 after printing the reason.
int open_socket(const UdpListenOptions& options, std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    fmt::print(stderr, "saloam-listen: error: socket: {}\n", std::strerror(errno));
    return -1;
  }
  const int on = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof(on));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  const std::string& bind_to = options.group.empty() ? options.bind_address : options.group;
  if (::inet_pton(AF_INET, bind_to.c_str(), &address.sin_addr) != 1) {
    fmt::print(stderr, "saloam-listen: error: '{}' is not an IPv4 address\n", bind_to);
    ::close(fd);
    return -1;
  }
  if (::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) < 0) {
    fmt::print(stderr, "saloam-listen: error: bind {}:{}: {}\n", bind_to, port, std::strerror(errno));
    ::close(fd);
    return -1;
  }
  if (!options.group.empty()) {
    ip_mreq request{};
    request.imr_multiaddr = address.sin_addr;
    ::inet_pton(AF_INET, options.bind_address.c_str(), &request.imr_interface);
    if (::setsockopt(fd, IPPROTO_IP, IP_ADD_MEMBERSHIP, &request, sizeof(request)) < 0) {
      fmt::print(stderr, "saloam-listen: error: join multicast group {}: {}\n", options.group, std::strerror(errno));
      ::close(fd);
      return -1;
    }
  }
  return fd;
}

}  // namespace

bool listen_udp(const UdpListenOptions& options, ListenOutput& out) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::array<pollfd, 2> fds{};
  std::size_t nfds = 0;
  const int pose_fd = open_socket(options, options.pose_port);
  if (pose_fd < 0) return false;
  fds[nfds++] = {pose_fd, POLLIN, 0};
  int status_fd = -1;
  if (options.status_port != 0) {
    status_fd = open_socket(options, options.status_port);
    if (status_fd < 0) {
      ::close(pose_fd);
      return false;
    }
    fds[nfds++] = {status_fd, POLLIN, 0};
  }
  // Always printed (also with --quiet): scripts wait for this line before they send.
  fmt::print("listening: poses on {}:{}{}\n", options.group.empty() ? options.bind_address : options.group,
                       options.pose_port,
             options.status_port ? fmt::format(", status on port {}", options.status_port) : "");
  std::fflush(stdout);

  SequenceTracker pose_sequence(std::uint64_t{1} << 32);
  SequenceTracker status_sequence(std::uint64_t{1} << 32);
  std::array<std::uint8_t, 2048> buffer{};
  const auto start = std::chrono::steady_clock::now();
  bool timed_out = false;
  while (!g_stop && (options.count == 0 || out.totals.poses < options.count)) {
    int wait_ms = 200;
    if (options.timeout_s > 0) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (elapsed >= options.timeout_s) {
        timed_out = true;
        break;
      }
      wait_ms = std::min(wait_ms, static_cast<int>((options.timeout_s - elapsed) * 1000.0) + 1);
    }
    if (::poll(fds.data(), nfds, wait_ms) <= 0) continue;
    for (std::size_t i = 0; i < nfds; ++i) {
      if (!(fds[i].revents & POLLIN)) continue;
      const ssize_t got = ::recv(fds[i].fd, buffer.data(), buffer.size(), MSG_DONTWAIT);
      if (got < 0) continue;
      const std::span<const std::uint8_t> datagram(buffer.data(), static_cast<std::size_t>(got));
      std::string error;
      if (fds[i].fd == pose_fd) {
        const auto message = udp_pose::decode_pose(datagram, error);
        if (!message) {
          (error.find("CRC") != std::string::npos ? out.totals.crc_errors : out.totals.malformed)++;
          out.problem(error);
          continue;
        }
        if (const auto skipped = pose_sequence.observe(message->sequence)) {
          ++out.totals.sequence_gaps;
          out.problem(fmt::format("pose sequence {}: {} datagram(s) missing", message->sequence, skipped));
        }
        out.pose("udp", message->sequence, message->pose);
      } else {
        const auto message = udp_pose::decode_status(datagram, error);
        if (!message) {
          (error.find("CRC") != std::string::npos ? out.totals.crc_errors : out.totals.malformed)++;
          out.problem(error);
          continue;
        }
        if (const auto skipped = status_sequence.observe(message->sequence)) {
          ++out.totals.sequence_gaps;
          out.problem(fmt::format("status sequence {}: {} datagram(s) missing", message->sequence, skipped));
        }
        ++out.totals.status;
        const auto& r = message->report;
        out.line(fmt::format("udp status seq={} packets/s={:.1f} scans/s={:.2f} latency_ms p50={:.2f} p99={:.2f} "
                             "drops={{receiver {} ring {} labels {} odometry {} mapping {} publisher {}}} "
                             "sensor={} labels={} degenerate=0x{:02X} can={} can_sent={} can_dropped={}",
                             message->sequence, r.packets_per_s, r.scans_per_s, r.latency_p50_ms, r.latency_p99_ms,
                             r.drops[0], r.drops[1], r.drops[2], r.drops[3], r.drops[4], r.drops[5],
                             r.sensor_present ? "present" : "LOST", udp_pose::to_string(r.label_source),
                             r.degenerate_axes, r.can_open ? "open" : "closed", r.can_frames_sent,
                             r.can_frames_dropped));
      }
      std::fflush(stdout);
    }
  }
  out.totals.lost = pose_sequence.lost() + status_sequence.lost();
  out.totals.out_of_order = pose_sequence.out_of_order() + status_sequence.out_of_order();
  ::close(pose_fd);
  if (status_fd >= 0) ::close(status_fd);
  if (timed_out) {
    fmt::print(stderr, "saloam-listen: error: timeout after {} s with {} of {} poses\n", options.timeout_s,
               out.totals.poses, options.count);
    return options.count == 0;
  }
  return true;
}

}  // namespace saloam::listen
