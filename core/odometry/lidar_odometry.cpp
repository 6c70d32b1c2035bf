#include "core/odometry/lidar_odometry.hpp"

#include <chrono>

#include "core/pose/pose_estimate.hpp"

namespace saloam::odometry {
namespace {

using Clock = std::chrono::steady_clock;

double elapsed_ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

}  // namespace

std::uint32_t to_pose_status(std::uint32_t odometry_status) {
  std::uint32_t status = 0;
  if ((odometry_status & kOdometryHeld) != 0) status |= kPoseHeld;
  else status |= kPoseValid;
  if ((odometry_status & kOdometryDegenerate) != 0) status |= kPoseDegenerate;
  return status;
}

LidarOdometry::LidarOdometry(LidarOdometryConfig config)
    : config_(config),
      helper_(config.threads >= 2 ? std::make_unique<parallel::HelperThread>("saloam-odom2") : nullptr),
      filter_(config.filter, helper_.get()),
      extractor_(config.features, helper_.get()),
      frame_to_frame_(config.odometry, helper_.get()) {}

void LidarOdometry::process(const Scan& scan, std::span<const std::uint32_t> labels, preprocess::LabelKind kind,
                            OdometryOutput& out) {
  estimate(scan, labels, kind, out);
  finish(out);
}

void LidarOdometry::estimate(const Scan& scan, std::span<const std::uint32_t> labels, preprocess::LabelKind kind,
                             OdometryOutput& out) {
  const auto start = Clock::now();
  registered_ = false;
  out.scan_sequence = scan.sequence;
  out.timings = StageTimings{};
  out.solve_rounds = 0;
  const std::int64_t scan_end_stamp_ns = scan.device_stamp_ns + scan.duration_ns;

  const auto filter_result = filter_.run(scan, labels, kind, kept_, out.filter);
  out.timings.filter_ms = elapsed_ms(start);
  if (filter_result == preprocess::FilterResult::kLabelMismatch) {
    frame_to_frame_.hold(kOdometryLabelMismatch, scan_end_stamp_ns, out);
  } else if (kept_.empty()) {
    frame_to_frame_.hold(kOdometryEmptyScan, scan_end_stamp_ns, out);
  } else {
    const auto features_start = Clock::now();
    // Registration matches sharp edges and flat planes only: the less-flat planes (the next
    // scan's reference and mapping's input) are made in finish(), after the pose, unless the
    // test for too few features needs them (edges alone too few: never on a real scan).
    extractor_.extract_all_but_planes(kept_, scan.sequence, features_);
    planes_pending_ = features_.edges.size() >= config_.odometry.min_features;
    if (!planes_pending_) extractor_.extract_planes(features_);
    out.timings.features_ms = elapsed_ms(features_start);
    registered_ = frame_to_frame_.register_scan(features_, scan_end_stamp_ns, out);
  }
  counters_.add(out.status);
  out.timings.pose_ms = out.timings.total_ms = elapsed_ms(start);
}

void LidarOdometry::finish(OdometryOutput& out) {
  const auto start = Clock::now();
  if (planes_pending_) {
    planes_pending_ = false;
    extractor_.extract_planes(features_);
  }
  if (registered_) {
    registered_ = false;
    frame_to_frame_.update_reference(features_, out);
  }
  out.timings.reference_ms = elapsed_ms(start);
  out.timings.total_ms += out.timings.reference_ms;
}

void LidarOdometry::warm_up(const Scan& scan, std::span<const std::uint32_t> labels, preprocess::LabelKind kind) {
  const OdometryCounters counters = counters_;
  OdometryOutput out;
  process(scan, labels, kind, out);  // the first scan: the reference
  process(scan, labels, kind, out);  // against itself: the searches and the solve
  frame_to_frame_.restart();
  counters_ = counters;
  kept_.clear();
  features_.clear();
}

}  // namespace saloam::odometry
