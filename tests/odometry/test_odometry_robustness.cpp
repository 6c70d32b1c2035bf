// Bad or empty scans do not break odometry: the pose holds, the status says why, and the next
// usable scans continue from the constant-velocity prediction.

#include <gtest/gtest.h>

#include <limits>

#include "core/odometry/lidar_odometry.hpp"
#include "core/odometry/se3.hpp"
#include "core/pose/pose_estimate.hpp"
#include "tests/odometry/synthetic_lidar.hpp"

namespace saloam::odometry {
namespace {

Eigen::Isometry3d step() { return test::forward_and_turn(); }

Scan good_scan(int index) {
  return test::box_room_scan(scale_motion(step(), index), static_cast<std::uint64_t>(index));
}

LidarOdometry make_odometry() {
  LidarOdometryConfig config;
  config.features.mode = features::FeatureMode::kGeometric;
  config.odometry.deskew = false;
  return LidarOdometry(config);
}

double position_error(const OdometryOutput& out, int index) {
  return (out.T_odom_lidar.translation() - scale_motion(step(), index).translation()).norm();
}

TEST(OdometryRobustness, EmptyAndBadScansHoldThePoseAndTheNextScansRecover) {
  LidarOdometry odometry = make_odometry();
  OdometryOutput out;
  odometry.process(good_scan(0), {}, preprocess::LabelKind::kNone, out);
  EXPECT_EQ(out.status, kOdometryFirstScan);
  odometry.process(good_scan(1), {}, preprocess::LabelKind::kNone, out);
  EXPECT_EQ(out.status, 0U) << describe_status(out.status);
  EXPECT_LT(position_error(out, 1), 0.03);
  const Eigen::Isometry3d held = out.T_odom_lidar;

  // Scan 2: empty. Held, features empty, publishers see kPoseHeld.
  Scan empty;
  empty.sequence = 2;
  odometry.process(empty, {}, preprocess::LabelKind::kNone, out);
  EXPECT_EQ(out.status, kOdometryEmptyScan | kOdometryHeld);
  EXPECT_FALSE(out.used());
  EXPECT_TRUE(out.T_odom_lidar.isApprox(held));
  EXPECT_TRUE(out.features.edges.empty() && out.features.planes.empty());
  EXPECT_EQ(to_pose_status(out.status) & (saloam::kPoseHeld | saloam::kPoseValid), saloam::kPoseHeld);
  EXPECT_EQ(out.scan_sequence, 2U);

  // Scan 3: predicted across the gap (two intervals), becomes the new reference.
  odometry.process(good_scan(3), {}, preprocess::LabelKind::kNone, out);
  EXPECT_EQ(out.status, kOdometryPredicted);
  EXPECT_LT(position_error(out, 3), 0.08);

  // Scan 4: solved again.
  odometry.process(good_scan(4), {}, preprocess::LabelKind::kNone, out);
  EXPECT_EQ(out.status, 0U) << describe_status(out.status);
  EXPECT_LT(position_error(out, 4), 0.1);
  EXPECT_EQ(odometry.counters().scans, 5U);
  EXPECT_EQ(odometry.counters().held, 1U);
  EXPECT_EQ(odometry.counters().empty, 1U);
  EXPECT_EQ(odometry.counters().predicted, 1U);
}

TEST(OdometryRobustness, NonFiniteAndTinyScansAreHeldWithTheirReason) {
  LidarOdometry odometry = make_odometry();
  OdometryOutput out;
  Scan nan_scan;
  for (int i = 0; i < 1000; ++i) {
    LidarPoint p;
    p.x_m = std::numeric_limits<float>::quiet_NaN();
    p.y_m = i % 2 == 0 ? std::numeric_limits<float>::infinity() : 1.0F;
    nan_scan.points.push_back(p);
  }
  odometry.process(nan_scan, {}, preprocess::LabelKind::kNone, out);
  EXPECT_EQ(out.status, kOdometryEmptyScan | kOdometryHeld);
  EXPECT_EQ(out.filter.non_finite, 1000U);
  EXPECT_EQ(out.filter.kept, 0U);

  Scan tiny;
  for (int i = 0; i < 30; ++i) tiny.points.push_back({.x_m = 10.0F + 0.01F * i, .y_m = 1.0F, .z_m = 0.0F});
  odometry.process(tiny, {}, preprocess::LabelKind::kNone, out);
  EXPECT_EQ(out.status, kOdometryTooFewFeatures | kOdometryHeld);

  // The first usable scan after all this defines the odometry frame.
  odometry.process(good_scan(0), {}, preprocess::LabelKind::kNone, out);
  EXPECT_EQ(out.status, kOdometryFirstScan);
  EXPECT_TRUE(out.T_odom_lidar.isApprox(Eigen::Isometry3d::Identity()));
}

TEST(OdometryRobustness, LabelCountMismatchIsRefusedNotShifted) {
  LidarOdometryConfig config;  // semantic
  config.odometry.deskew = false;
  LidarOdometry odometry(config);
  OdometryOutput out;
  const Scan scan = good_scan(0);
  const std::vector<std::uint32_t> short_labels(scan.points.size() - 1, semantic::kRoad);
  odometry.process(scan, short_labels, preprocess::LabelKind::kWithMotion, out);
  EXPECT_EQ(out.status, kOdometryLabelMismatch | kOdometryHeld);
  EXPECT_EQ(describe_status(out.status), "label-mismatch|held");

  // Labels that are not SemanticKITTI ids are dropped and counted, nothing else happens.
  const std::vector<std::uint32_t> garbage(scan.points.size(), 0xFFFF1234u);
  odometry.process(scan, garbage, preprocess::LabelKind::kWithMotion, out);
  EXPECT_EQ(out.filter.unknown_label + out.filter.too_close, out.filter.input);
  EXPECT_EQ(out.status, kOdometryEmptyScan | kOdometryHeld);
}

}  // namespace
}  // namespace saloam::odometry
