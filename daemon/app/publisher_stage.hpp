#pragma once
// The publisher thread: one result per scan from the pipeline -> the CAN frames and the UDP
// pose datagram. Neither publisher blocks (a send that cannot go now is dropped and counted).
// Measures the latency from the scan's last packet (PoseEstimate::host_stamp_ns) to the UDP
// datagram, to the CAN frames, and to both (the status report's latency).

#include <atomic>
#include <cstdint>
#include <optional>
#include <thread>

#include "daemon/app/doorbell.hpp"
#include "daemon/app/label_stage.hpp"
#include "core/pipeline/pipeline.hpp"
#include "daemon/app/stage_control.hpp"
#include "daemon/status/latency_histogram.hpp"
#include "drivers/can/can_publisher.hpp"
#include "drivers/udp_pose/udp_publisher.hpp"

namespace saloam::app {

struct PublisherLatency {
  status::LatencyHistogram udp;   ///< last packet -> pose datagram sent
  status::LatencyHistogram can;   ///< last packet -> last CAN frame of the pose sent
  status::LatencyHistogram both;  ///< last packet -> the pose is out on every enabled output
  /// The odometry thread's time on the scan (core/pipeline's timings: filter, features,
  /// frame-to-frame, visibility image): recorded for every scan, also in lossless replays.
  status::LatencyHistogram odometry;
};

/// While the sensor is lost, the last pose goes out again every `held_period_ns`, flagged
/// kPoseHeld | kPoseSensorLost without kPoseValid, so that CAN and UDP consumers keep their
/// alive counters and see why the pose stopped moving (0: silence instead).
struct HeldPoseConfig {
  std::int64_t held_period_ns = 100'000'000;
};

class PublisherStage {
 public:
  /// `can` / `udp` may be null (disabled). `own_bell`: the bell the pipeline rings with each
  /// result (its result_ready). `upstream`: the labeller (after it finished, the pipeline's
  /// results end). `measure_latency` off for lossless replays, whose host stamps are capture
  /// times.
  PublisherStage(pipeline::Pipeline& pipeline, Doorbell& own_bell, const StageControl& upstream, const LabelStage& labels,
                 can::CanPublisher* can, udp_pose::UdpPublisher* udp, logging::EventQueue& events,
                 StageControl& control, bool measure_latency = true, HeldPoseConfig held = {});

  void start();
  void stop() { thread_.stop(); }

  /// The supervisor's view of the sensor (status.sensor_timeout_ms), read by this thread.
  void set_sensor_lost(bool lost) { sensor_lost_.store(lost, std::memory_order_relaxed); }

  std::uint64_t poses_published() const { return poses_.load(std::memory_order_relaxed); }
  std::uint64_t held_poses_published() const { return held_.load(std::memory_order_relaxed); }
  std::uint32_t last_pose_status() const { return last_status_.load(std::memory_order_relaxed); }
  std::uint8_t last_degenerate_axes() const { return last_axes_.load(std::memory_order_relaxed); }
  const PublisherLatency& latency() const { return latency_; }

 private:
  void run(std::stop_token stop);
  void publish(pipeline::ScanResult& result);
  /// To every output; with `measure`, the latency from the pose's last packet to each send.
  void send(const PoseEstimate& pose, bool measure);
  void publish_held(std::int64_t now_ns);
  /// A CAN open that failed since the last look: its reason to the log (this thread owns it).
  void report_can_open_failure();

  pipeline::Pipeline* pipeline_;
  Doorbell* own_bell_;
  const StageControl* upstream_;
  const LabelStage* labels_;
  can::CanPublisher* can_;
  udp_pose::UdpPublisher* udp_;
  logging::EventQueue* events_;
  StageControl* control_;
  bool measure_latency_;
  HeldPoseConfig held_config_;
  PublisherLatency latency_;
  PoseEstimate last_pose_;
  bool have_pose_ = false;
  std::int64_t last_send_ns_ = 0;  // monotonic
  std::uint64_t can_open_failures_seen_ = 0;
  std::atomic<bool> sensor_lost_{false};
  std::atomic<std::uint64_t> held_{0};
  std::atomic<std::uint64_t> poses_{0};
  std::atomic<std::uint32_t> last_status_{0};
  std::atomic<std::uint8_t> last_axes_{0};
  StageThread thread_;  // last: stopped before the members its loop uses are destroyed
};

}  // namespace saloam::app
