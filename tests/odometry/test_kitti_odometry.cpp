// Odometry on the six real KITTI seq-00 scans (deskew off: they are motion-compensated):
// per-frame motion against the stereo ORB-SLAM2 and S-PTAM trajectories, and determinism (with
// and without the helper thread).

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "core/odometry/lidar_odometry.hpp"
#include "tests/odometry/kitti_frames.hpp"

namespace saloam::odometry {
namespace {

using test::kKittiFrames;

struct Step {
  double forward_m = 0.0;
  double angle_deg = 0.0;
  double yaw_deg = 0.0;
  std::uint32_t status = 0;
  std::uint32_t correspondences = 0;
};

double angle_deg(const Eigen::Isometry3d& T) {
  return Eigen::AngleAxisd(T.rotation()).angle() * 180.0 / std::numbers::pi;
}

struct RunResult {
  std::vector<Step> steps;             // frames 1.. (motion from the previous frame)
  std::vector<Eigen::Isometry3d> poses;  // T_odom_lidar of every frame
  std::vector<preprocess::FilterCounters> filter;
};

RunResult run(features::FeatureMode mode, int frames, preprocess::LabelKind kind, std::uint32_t threads = 2) {
  LidarOdometryConfig config;
  config.threads = threads;
  config.features.mode = mode;
  config.odometry.deskew = false;  // KITTI .bin scans are motion-compensated
  LidarOdometry odometry(config);
  OdometryOutput out;
  RunResult result;
  for (int frame = 0; frame < frames; ++frame) {
    const Scan scan = test::load_kitti_scan(test::data_file(test::kitti_scan_path(frame)), frame);
    std::vector<std::uint32_t> labels;
    if (kind != preprocess::LabelKind::kNone) {
      labels = kitti::read_label_file(test::data_file(test::kitti_label_path(frame)), scan.points.size());
    }
    odometry.process(scan, labels, kind, out);
    result.poses.push_back(out.T_odom_lidar);
    result.filter.push_back(out.filter);
    std::printf("frame %d %s: %s, corr %u+%u, step %.3f m %.3f deg (yaw %.3f), min eigenvalue %.0f\n", frame,
                features::to_string(mode).data(), describe_status(out.status).c_str(), out.correspondences.edges,
                out.correspondences.planes, out.T_prev_curr.translation().norm(), angle_deg(out.T_prev_curr),
                Eigen::AngleAxisd(out.T_prev_curr.rotation()).axis().z() * angle_deg(out.T_prev_curr),
                out.degeneracy.eigenvalues[0]);
    if (frame == 0) {
      EXPECT_EQ(out.status, kOdometryFirstScan);
      continue;
    }
    Step step;
    step.forward_m = out.T_prev_curr.translation().x();
    step.angle_deg = angle_deg(out.T_prev_curr);
    step.yaw_deg = Eigen::AngleAxisd(out.T_prev_curr.rotation()).axis().z() * step.angle_deg;
    step.status = out.status;
    step.correspondences = out.correspondences.total();
    result.steps.push_back(step);
  }
  return result;
}

// Per-frame travel of a KITTI trajectory file (camera frame; the norm does not depend on it).
std::vector<double> reference_steps(const char* file) {
  const auto path = test::data_file(std::string("kitti_odometry_seq00_trajectories/") + file);
  const auto poses = test::read_kitti_poses(path, kKittiFrames);
  std::vector<double> steps;
  for (std::size_t i = 1; i < poses.size(); ++i) steps.push_back((poses[i - 1].inverse() * poses[i]).translation().norm());
  return steps;
}

// The data README: stereo ORB-SLAM2 0.666-0.735 m, S-PTAM 0.697-0.761 m, yaw 0.16-0.27 deg per
// frame (the KITTI ground truth here is an interpolation, 0.859 m: not used).
void expect_plausible(const std::vector<Step>& steps) {
  const auto orb = reference_steps("KITTI_00_ORB.txt");
  const auto sptam = reference_steps("KITTI_00_SPTAM.txt");
  ASSERT_EQ(orb.size(), 5U);
  ASSERT_EQ(sptam.size(), 5U);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i + 1));
    const double stereo = 0.5 * (orb[i] + sptam[i]);
    EXPECT_EQ(steps[i].status, 0U) << describe_status(steps[i].status);
    EXPECT_GT(steps[i].correspondences, 1000U);
    EXPECT_NEAR(steps[i].forward_m, stereo, 0.05);
    EXPECT_GT(steps[i].yaw_deg, 0.12);
    EXPECT_LT(steps[i].yaw_deg, 0.32);
    EXPECT_LT(steps[i].angle_deg, 0.4);  // yaw plus a little roll and pitch
  }
}

bool require_frames(int frames, bool labels) {
  for (int frame = 0; frame < frames; ++frame) {
    if (test::data_file(test::kitti_scan_path(frame)).empty()) return false;
    if (labels && test::data_file(test::kitti_label_path(frame)).empty()) return false;
  }
  return !test::data_file("kitti_odometry_seq00_trajectories/KITTI_00_ORB.txt").empty() &&
         !test::data_file("kitti_odometry_seq00_trajectories/KITTI_00_SPTAM.txt").empty();
}

#define SALOAM_REQUIRE_KITTI(frames, labels)                                                               \
  if (!require_frames(frames, labels))                                                                     \
  GTEST_SKIP() << "KITTI seq-00 scans, labels or trajectories not found below SALOAM_DATA_DIR='"           \
               << test::env_path("SALOAM_DATA_DIR").string() << "' (see ../shared/data/README.md)"

TEST(KittiOdometry, GeometricModeMatchesStereoTrajectories) {
  SALOAM_REQUIRE_KITTI(kKittiFrames, false);
  const RunResult result = run(features::FeatureMode::kGeometric, kKittiFrames, preprocess::LabelKind::kNone);
  ASSERT_EQ(result.steps.size(), 5U);
  expect_plausible(result.steps);
}

TEST(KittiOdometry, SemanticModeWithGroundTruthLabels) {
  SALOAM_REQUIRE_KITTI(test::kKittiLabelledFrames, true);
  const RunResult result = run(features::FeatureMode::kSemantic, test::kKittiLabelledFrames, preprocess::LabelKind::kWithMotion);
  ASSERT_EQ(result.steps.size(), 1U);
  expect_plausible(result.steps);
  // Filter 1 dropped the moving motorcyclist and the outliers (data README).
  EXPECT_GT(result.filter[0].moving, 0U);
  EXPECT_GT(result.filter[0].outlier, 0U);
}

TEST(KittiOdometry, SemanticModeWithLabelsWithoutMotion) {
  // Treated as a labeller's output: movable points are clustered and marked, not dropped.
  SALOAM_REQUIRE_KITTI(test::kKittiLabelledFrames, true);
  const RunResult result =
      run(features::FeatureMode::kSemantic, test::kKittiLabelledFrames, preprocess::LabelKind::kWithoutMotion);
  expect_plausible(result.steps);
  EXPECT_GT(result.filter[0].movable_clusters, 5U);  // 13 cars in the labels
  EXPECT_GT(result.filter[0].movable_undecided, 1000U);
}

// Determinism, and the helper thread (half the rings' features, half the searches) changes
// nothing: the second run is on one thread.
TEST(KittiOdometry, TwoRunsGiveTheSamePosesBitForBitOnOneThreadOrTwo) {
  SALOAM_REQUIRE_KITTI(kKittiFrames, false);
  SALOAM_REQUIRE_KITTI(test::kKittiLabelledFrames, true);
  for (const auto mode : {features::FeatureMode::kGeometric, features::FeatureMode::kSemantic}) {
    const int frames = mode == features::FeatureMode::kSemantic ? test::kKittiLabelledFrames : kKittiFrames;
    const auto kind = mode == features::FeatureMode::kSemantic ? preprocess::LabelKind::kWithMotion
                                                               : preprocess::LabelKind::kNone;
    const RunResult first = run(mode, frames, kind);
    const RunResult second = run(mode, frames, kind, 1);
    ASSERT_EQ(first.poses.size(), second.poses.size());
    for (std::size_t i = 0; i < first.poses.size(); ++i) {
      EXPECT_EQ(std::memcmp(first.poses[i].matrix().data(), second.poses[i].matrix().data(), sizeof(double) * 16), 0)
          << features::to_string(mode) << " frame " << i;
    }
  }
}

}  // namespace
}  // namespace saloam::odometry
