#pragma once
// Publishes poses on a SocketCAN interface without ever blocking: every failure is counted
// and the caller keeps running; a missing interface is re-opened every second.

#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "core/pose/pose_estimate.hpp"
#include "drivers/can/can_socket.hpp"
#include "drivers/can/pose_frames.hpp"

namespace saloam::can {

enum class CanFormat : std::uint8_t {
  kClassic,  ///< the seven classic frames (0x300..0x306)
  kFd,       ///< the one CAN FD frame (0x310); the interface needs MTU 72
  kBoth,     ///< both, on an FD interface
};

struct CanPublisherConfig {
  std::string interface = "can0";           ///< SocketCAN interface name
  CanFormat format = CanFormat::kClassic;   ///< which frames to send
  std::uint32_t every_nth_pose = 1;         ///< publish every Nth pose (1: all, 10 Hz at 600 rpm)
  FrameIds ids;                             ///< CAN ids and E2E Data IDs
  int send_buffer_bytes = 0;                ///< SO_SNDBUF in bytes, 0 = kernel default
  std::int64_t reopen_interval_ns = 1'000'000'000;  ///< retry period for a missing interface, ns
};

/// The first problem of `config`, naming its field, or nothing.
std::optional<std::string> validate(const CanPublisherConfig& config);

/// What happened to the frames (cumulative). Frames not sent are dropped, never queued.
struct CanCounters {
  std::uint64_t poses_published = 0;      ///< poses whose frames were handed to the socket layer
  std::uint64_t poses_skipped = 0;        ///< poses left out by every_nth_pose
  std::uint64_t frames_sent = 0;
  std::uint64_t dropped_queue_full = 0;   ///< EAGAIN / ENOBUFS: socket buffer or qdisc full
  std::uint64_t dropped_link_down = 0;    ///< ENETDOWN: interface down or controller bus-off
  std::uint64_t dropped_no_interface = 0; ///< the socket is not open (missing interface, ENODEV)
  std::uint64_t dropped_other = 0;        ///< any other send error
  std::uint64_t open_failures = 0;        ///< failed open attempts
  std::uint64_t opens = 0;                ///< successful opens (1 + re-opens)
  std::uint64_t error_frames = 0;         ///< error frames received from the controller
  std::uint64_t bus_off = 0;              ///< bus-off error frames
  int last_errno = 0;                     ///< errno of the last failure, 0 if none
  bool open = false;                      ///< the socket is open now
};

class CanPublisher {
 public:
  explicit CanPublisher(CanPublisherConfig config);

  /// Packs and sends `pose` (or skips it, see every_nth_pose); `now_ns` is a monotonic time
  /// used only for the re-open schedule. Never blocks; never throws.
  void publish(const PoseEstimate& pose, std::int64_t now_ns);
  void publish(const PoseEstimate& pose);  ///< with CLOCK_MONOTONIC

  /// Re-opens a missing interface when due and reads error frames; call it periodically
  /// when no poses flow.
  void poll(std::int64_t now_ns);

  /// Thread-safe snapshot (the status thread reads it while the publisher thread sends).
  [[nodiscard]] CanCounters counters() const;
  /// Why the last open failed ("" when open). Not thread-safe: publisher thread only.
  [[nodiscard]] const std::string& last_open_error() const { return open_error_; }
  /// Failed opens so far (any thread): the publisher thread reports each new one with
  /// last_open_error().
  [[nodiscard]] std::uint64_t open_failures() const { return counters_[kOpenFailures].load(std::memory_order_relaxed); }
  [[nodiscard]] const CanPublisherConfig& config() const { return config_; }

 private:
  enum Counter : std::size_t {
    kPosesPublished, kPosesSkipped, kFramesSent, kQueueFull, kLinkDown, kNoInterface, kOther,
    kOpenFailures, kOpens, kErrorFrames, kBusOff, kCounterCount
  };
  void count(Counter which, std::uint64_t n = 1) { counters_[which].fetch_add(n, std::memory_order_relaxed); }
  void ensure_open(std::int64_t now_ns);
  void send(const CanFrame& frame, std::int64_t now_ns);

  CanPublisherConfig config_;
  CanSocket socket_;
  std::string open_error_;
  std::optional<std::int64_t> next_open_ns_;  ///< empty: open now
  std::uint64_t pose_count_ = 0;
  std::uint8_t classic_counter_ = 0;  ///< Profile 1, 0..14
  std::uint8_t fd_counter_ = 0;       ///< Profile 5, 0..255
  std::array<CanFrame, kClassicMessageCount> frames_{};
  std::array<std::atomic<std::uint64_t>, kCounterCount> counters_{};
  std::atomic<int> last_errno_{0};
  std::atomic<bool> open_{false};
};

}  // namespace saloam::can
