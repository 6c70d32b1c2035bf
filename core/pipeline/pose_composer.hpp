#pragma once
// The published pose (METHOD.md section 0, last line): the newest map correction composed with
// the newest odometry, with status, degenerate axes, covariance and velocities.
//
// How degeneracy and covariance combine. The pose is C * T_odom_lidar(k), where the correction
// C came from mapping scan j <= k. C fixes the pose at scan j in the directions mapping's solve
// constrained; the odometry increments of scans j+1..k add their own errors on top. So:
//  - degenerate_axes = mapping's axes at j | odometry's axes of every scan in (j, k];
//  - covariance = sigma^2 (pinv(I_map,j) + sum over (j, k] of pinv(I_odo)), each information in
//    its scan's LiDAR frame (close to scan k's for the few scans between), eigenvalues floored so
//    that an unconstrained direction gets max_variance; rotations unscaled from the lever of
//    DegeneracyConfig. An approximation: it ignores correlations and the frame change between
//    scans; it is what the flag "how far to trust this" needs, not a filter's covariance.
// With mapping off the odometry increments accumulate from the first scan (dead reckoning).
// A held scan (odometry could not use it) publishes the previous pose again, with kPoseHeld.

#include <array>
#include <cstdint>

#include <Eigen/Geometry>

#include "core/odometry/odometry_output.hpp"
#include "core/pose/pose_estimate.hpp"

namespace saloam::pipeline {

/// What the mapping thread publishes after each scan it maps.
struct Correction {
  bool valid = false;         ///< false until the first mapped scan
  std::uint64_t index = 0;    ///< pipeline index of the mapped scan
  bool solved = false;        ///< mapping solved that scan (not first, skipped, too small or failed)
  Eigen::Isometry3d T_world_odom = Eigen::Isometry3d::Identity();
  std::uint8_t degenerate_axes = 0;  ///< odometry::DegenerateAxis bits of mapping's solve, LiDAR frame
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();  ///< scaled, LiDAR frame
};

struct PoseComposerConfig {
  double residual_sigma_m = 0.05;  ///< standard deviation of one point residual (covariance scale), m
  double max_variance = 1e4;       ///< variance of a direction nothing constrains, m^2 or rad^2
  double rotation_lever_m = 10.0;  ///< lever of the information's rotation scaling (DegeneracyConfig), m
  /// A correction older than this many scans marks the pose kPoseMappingLagging.
  std::uint32_t max_correction_age_scans = 2;
};

class PoseComposer {
 public:
  explicit PoseComposer(PoseComposerConfig config = {});

  /// The pose of scan `index` (0, 1, 2, ... in pipeline order) from its odometry and the newest
  /// correction. `mapping` says whether mapping runs at all; `mapping_dropped` whether mapping
  /// skipped a scan since the previous call (its queue was full). Call once per scan, in order.
  PoseEstimate compose(std::uint64_t index, std::int64_t host_stamp_ns, const odometry::OdometryOutput& odometry,
                       const Correction& correction, bool mapping, bool mapping_dropped);

 private:
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  struct Step {  // what odometry said about one scan
    std::uint64_t index = ~std::uint64_t{0};
    std::uint8_t axes = 0;
    Matrix6d covariance = Matrix6d::Zero();  // scaled coordinates, sigma^2 included
  };
  static constexpr std::size_t kHistory = 64;

  Matrix6d covariance_of(const Eigen::Matrix<double, 6, 1>& eigenvalues, const Matrix6d& eigenvectors) const;

  PoseComposerConfig config_;
  std::array<Step, kHistory> history_{};
  Matrix6d dead_reckoning_ = Matrix6d::Zero();
  Eigen::Isometry3d last_T_world_lidar_ = Eigen::Isometry3d::Identity();
  bool have_stamp_ = false;
  std::int64_t last_stamp_ns_ = 0;
  Eigen::Vector3d v_world_mps_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_lidar_radps_ = Eigen::Vector3d::Zero();
};

}  // namespace saloam::pipeline
