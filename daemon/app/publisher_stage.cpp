#include "daemon/app/publisher_stage.hpp"

#include <chrono>

#include "daemon/app/clock.hpp"
#include "daemon/app/thread_cpu.hpp"

namespace saloam::app {
namespace {
// The pipeline rings the bell with each result; without one the thread still wakes this often
// for its heartbeat, the CAN interface's errors and the held pose.
constexpr std::chrono::milliseconds kIdleWait{10};
}  // namespace

PublisherStage::PublisherStage(pipeline::Pipeline& pipeline, Doorbell& own_bell, const StageControl& upstream,
                               const LabelStage& labels, can::CanPublisher* can, udp_pose::UdpPublisher* udp,
                               logging::EventQueue& events, StageControl& control, bool measure_latency,
                               HeldPoseConfig held)
    : pipeline_(&pipeline),
      own_bell_(&own_bell),
      upstream_(&upstream),
      labels_(&labels),
      can_(can),
      udp_(udp),
      events_(&events),
      control_(&control),
      measure_latency_(measure_latency),
      held_config_(held) {}

void PublisherStage::start() {
  thread_.start([this](std::stop_token stop) { run(stop); });
}

void PublisherStage::send(const PoseEstimate& pose, bool measure) {
  auto record = [&](status::LatencyHistogram& histogram) {
    if (measure) histogram.record_ns(realtime_ns() - pose.host_stamp_ns);
  };
  if (udp_ != nullptr) {
    udp_->publish(pose, realtime_ns());
    record(latency_.udp);
  }
  if (can_ != nullptr) {
    can_->publish(pose, monotonic_ns());
    record(latency_.can);
    report_can_open_failure();
  }
  record(latency_.both);
  last_send_ns_ = monotonic_ns();
}

void PublisherStage::report_can_open_failure() {
  const std::uint64_t failures = can_->open_failures();
  if (failures == can_open_failures_seen_) return;
  can_open_failures_seen_ = failures;
  events_->push(logging::EventCode::kCanOpenFailed, static_cast<std::int64_t>(failures), 0, can_->last_open_error());
}

void PublisherStage::publish_held(std::int64_t now_ns) {
  if (!have_pose_ || held_config_.held_period_ns <= 0 || now_ns - last_send_ns_ < held_config_.held_period_ns) return;
  PoseEstimate held = last_pose_;
  held.status = (held.status & ~std::uint32_t{kPoseValid}) | kPoseHeld | kPoseSensorLost;
  held.v_world_mps.setZero();
  held.w_lidar_radps.setZero();
  send(held, false);
  held_.store(held_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
}

void PublisherStage::publish(pipeline::ScanResult& result) {
  PoseEstimate& pose = result.pose;
  pose.label_source = labels_->label_source_of(pose.scan_sequence);
  send(pose, measure_latency_);
  latency_.odometry.record_ns(static_cast<std::int64_t>(result.odometry_timings.pose_ms * 1e6));
  last_pose_ = pose;
  have_pose_ = true;
  last_status_.store(pose.status, std::memory_order_relaxed);
  last_axes_.store(pose.degenerate_axes, std::memory_order_relaxed);
  poses_.store(poses_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
}

void PublisherStage::run(std::stop_token stop) {
  name_this_thread("saloam-publish");
  if (can_ != nullptr) can_open_failures_seen_ = can_->open_failures();  // the daemon logged those
  pipeline::ScanResult result;
  while (!stop.stop_requested()) {
    control_->beat(stop, *events_);
    if (pipeline_->try_pop(result)) {
      publish(result);
      continue;
    }
    if (upstream_->finished()) {
      // The pipeline was told to finish: take the rest (bounded by the scans still inside it).
      while (!stop.stop_requested() && pipeline_->pop(result)) {
        control_->beat(stop, *events_);
        publish(result);
      }
      break;
    }
    if (can_ != nullptr) {
      can_->poll(monotonic_ns());  // re-open a missing interface, read error frames
      report_can_open_failure();
    }
    if (sensor_lost_.load(std::memory_order_relaxed)) publish_held(monotonic_ns());
    own_bell_->wait(kIdleWait, [this] { return pipeline_->result_waiting() || upstream_->finished(); });
  }
  control_->set_finished();
}

}  // namespace saloam::app
