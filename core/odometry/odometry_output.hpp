#pragma once
// What frame-to-frame odometry hands to mapping once per scan (docs/odometry.md).

#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Geometry>

#include "core/features/feature_set.hpp"
#include "core/preprocess/filter_counters.hpp"
#include "core/semantic/semantic_class.hpp"

namespace saloam::odometry {

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Why a scan's result is what it is (bit set; 0 = a normal solve).
enum OdometryStatus : std::uint32_t {
  kOdometryFirstScan = 1u << 0,          ///< no reference yet: the scan became the reference, pose = identity
  kOdometryEmptyScan = 1u << 1,          ///< no point survived filter 1: pose held
  kOdometryLabelMismatch = 1u << 2,      ///< label count != point count: scan refused, pose held
  kOdometryTooFewFeatures = 1u << 3,     ///< too few features to solve: pose held, reference kept
  kOdometryFewCorrespondences = 1u << 4, ///< fewer than the warning count (A-LOAM: 10) in a round
  kOdometryNoCorrespondences = 1u << 5,  ///< none at all: the constant-velocity prediction is used
  kOdometryDegenerate = 1u << 6,         ///< at least one direction unconstrained (degenerate_axes)
  kOdometryHeld = 1u << 7,               ///< pose held: the scan was not used
  kOdometrySolverFailed = 1u << 8,       ///< Ceres reported failure: the prediction is used
  kOdometryPredicted = 1u << 9,          ///< the motion is the constant-velocity prediction, not a solve
};
/// "first-scan|degenerate", or "ok".
std::string describe_status(std::uint32_t status);

/// Bits of PoseEstimate::degenerate_axes (x, y, z, roll, pitch, yaw).
enum DegenerateAxis : std::uint8_t {
  kAxisX = 1u << 0,
  kAxisY = 1u << 1,
  kAxisZ = 1u << 2,
  kAxisRoll = 1u << 3,
  kAxisPitch = 1u << 4,
  kAxisYaw = 1u << 5,
};

/// Correspondences of the last solve round.
struct CorrespondenceCounts {
  std::uint32_t edges = 0;   ///< point-to-line residuals
  std::uint32_t planes = 0;  ///< point-to-plane residuals
  /// Edge + plane residuals per label group (all in kInvalid in geometric mode).
  std::array<std::uint32_t, semantic::kLabelGroupCount> per_group{};
  std::uint32_t total() const { return edges + planes; }
};

/// Wall-clock milliseconds of each stage for this scan (not deterministic; never fed back).
struct StageTimings {
  double filter_ms = 0.0;
  double features_ms = 0.0;
  double association_ms = 0.0;  ///< correspondence search, all rounds
  double solve_ms = 0.0;        ///< Ceres, all rounds
  double degeneracy_ms = 0.0;
  double deskew_ms = 0.0;       ///< re-projection of the query features with the prediction
  double pose_ms = 0.0;         ///< filter to pose: what the published pose waits for
  /// After the pose: the features re-projected to the scan end and indexed as the next reference.
  double reference_ms = 0.0;
  double total_ms = 0.0;
};

/// Degeneracy analysis of the final solve (see degeneracy.hpp).
struct Degeneracy {
  /// Eigenvalues of the scaled information J^T J, ascending; rotations scaled to metres at
  /// the lever arm of OdometryConfig (roughly: count of unit constraints along that direction).
  Vector6d eigenvalues = Vector6d::Zero();
  /// Eigenvectors (columns, ordered as eigenvalues) in (x, y, z, roll, pitch, yaw) order.
  Eigen::Matrix<double, 6, 6> eigenvectors = Eigen::Matrix<double, 6, 6>::Identity();
  std::uint8_t axes = 0;  ///< DegenerateAxis bits of the directions below the threshold
};

/// Running totals since start, for the daemon's statistics (what a log line would say, without
/// logging from the odometry thread).
struct OdometryCounters {
  std::uint64_t scans = 0;
  std::uint64_t held = 0;                  ///< kOdometryHeld, for any reason below
  std::uint64_t empty = 0;                 ///< kOdometryEmptyScan
  std::uint64_t label_mismatch = 0;        ///< kOdometryLabelMismatch
  std::uint64_t too_few_features = 0;      ///< kOdometryTooFewFeatures
  std::uint64_t few_correspondences = 0;   ///< kOdometryFewCorrespondences (A-LOAM's warning)
  std::uint64_t predicted = 0;             ///< kOdometryPredicted: the motion was not solved
  std::uint64_t degenerate = 0;            ///< kOdometryDegenerate

  void add(std::uint32_t status);
};

/// The result of one scan. Frames: `odom` = the LiDAR at the end of the first scan.
struct OdometryOutput {
  std::uint64_t scan_sequence = 0;
  std::int64_t scan_end_stamp_ns = 0;  ///< device time of the scan end (pose time of validity)
  std::uint32_t status = 0;            ///< OdometryStatus bits
  Eigen::Isometry3d T_odom_lidar = Eigen::Isometry3d::Identity();  ///< LiDAR at scan end
  /// This scan's end in the frame of the previous used scan's end (A-LOAM q/t_last_curr).
  Eigen::Isometry3d T_prev_curr = Eigen::Isometry3d::Identity();
  Degeneracy degeneracy;
  CorrespondenceCounts correspondences;
  /// Association + solve rounds the scan's solve ran (0: not solved): the first solve runs
  /// until it converges, later ones stop after one round when the prediction was already right.
  std::uint32_t solve_rounds = 0;
  /// edges (less sharp) and planes (less flat) re-projected to the scan end frame, with labels;
  /// sharp_edges and flat_planes are left empty. Empty when the scan was not used.
  features::FeatureSet features;
  preprocess::FilterCounters filter;  ///< what filter 1 dropped and why
  StageTimings timings;

  /// The scan was used (pose updated or defined, features present); false when held.
  bool used() const { return (status & kOdometryHeld) == 0; }
};

}  // namespace saloam::odometry
