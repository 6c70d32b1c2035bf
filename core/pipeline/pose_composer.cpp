#include "core/pipeline/pose_composer.hpp"

#include <Eigen/Eigenvalues>

#include "core/odometry/lidar_odometry.hpp"

namespace saloam::pipeline {
namespace {

constexpr std::uint8_t kAllAxes = 0x3F;

}  // namespace

PoseComposer::PoseComposer(PoseComposerConfig config) : config_(config) {}

PoseComposer::Matrix6d PoseComposer::covariance_of(const Eigen::Matrix<double, 6, 1>& eigenvalues,
                                                   const Matrix6d& eigenvectors) const {
  const double sigma2 = config_.residual_sigma_m * config_.residual_sigma_m;
  const double floor = sigma2 / config_.max_variance;
  Eigen::Matrix<double, 6, 1> variances;
  for (int i = 0; i < 6; ++i) variances[i] = sigma2 / std::max(eigenvalues[i], floor);
  return eigenvectors * variances.asDiagonal() * eigenvectors.transpose();
}

PoseEstimate PoseComposer::compose(std::uint64_t index, std::int64_t host_stamp_ns,
                                   const odometry::OdometryOutput& odometry, const Correction& correction,
                                   bool mapping, bool mapping_dropped) {
  using odometry::OdometryStatus;
  const Matrix6d unconstrained = Matrix6d::Identity() * config_.max_variance;
  Step& step = history_[index % kHistory];
  step.index = index;
  step.axes = odometry.degeneracy.axes;
  const bool first = (odometry.status & odometry::kOdometryFirstScan) != 0;
  const bool solved = odometry.used() && (odometry.status & odometry::kOdometryPredicted) == 0;
  if (first) {
    step.covariance.setZero();  // the odometry frame is this scan
  } else if (solved) {
    step.covariance = covariance_of(odometry.degeneracy.eigenvalues, odometry.degeneracy.eigenvectors);
  } else {
    step.covariance = unconstrained;  // held or predicted: nothing measured
    step.axes = kAllAxes;
  }
  dead_reckoning_ += step.covariance;

  // The odometry steps the correction does not cover: (correction.index, index].
  std::uint8_t axes = 0;
  Matrix6d covariance = Matrix6d::Zero();
  if (!mapping) {
    covariance = dead_reckoning_;
    axes = step.axes;
  } else {
    const std::uint64_t from = correction.valid ? correction.index + 1 : 0;
    if (correction.valid) {
      axes = correction.degenerate_axes;
      if (correction.solved) {
        const Eigen::SelfAdjointEigenSolver<Matrix6d> solver(correction.information);
        covariance = covariance_of(solver.eigenvalues(), solver.eigenvectors());
      } else if (correction.index > 0) {
        covariance = unconstrained;
      }
    }
    if (index >= from && index - from >= kHistory) covariance += unconstrained;  // older than the history
    for (std::uint64_t i = index >= kHistory ? std::max(from, index - kHistory + 1) : from; i <= index; ++i) {
      const Step& s = history_[i % kHistory];
      if (s.index != i) continue;
      axes |= s.axes;
      covariance += s.covariance;
    }
  }
  const double lever2 = config_.rotation_lever_m * config_.rotation_lever_m;

  PoseEstimate pose;
  pose.scan_sequence = odometry.scan_sequence;
  pose.sensor_stamp_ns = odometry.scan_end_stamp_ns;
  pose.host_stamp_ns = host_stamp_ns;
  const Eigen::Isometry3d T_world_odom = correction.valid ? correction.T_world_odom : Eigen::Isometry3d::Identity();
  const bool held = (odometry.status & odometry::kOdometryHeld) != 0;
  pose.T_world_lidar = held ? last_T_world_lidar_ : T_world_odom * odometry.T_odom_lidar;
  last_T_world_lidar_ = pose.T_world_lidar;
  for (int i = 0; i < 6; ++i) {
    const double variance = i < 3 ? covariance(i, i) : covariance(i, i) / lever2;
    pose.covariance_diag[static_cast<std::size_t>(i)] = static_cast<float>(std::min(variance, config_.max_variance));
  }
  pose.degenerate_axes = axes;
  pose.status = odometry::to_pose_status(odometry.status);
  if (axes != 0) pose.status |= kPoseDegenerate;
  if (correction.valid && correction.solved) pose.status |= kPoseMapCorrected;
  if (mapping) {
    const std::uint64_t age = correction.valid ? index - correction.index : index + 1;
    if (mapping_dropped || age > config_.max_correction_age_scans) pose.status |= kPoseMappingLagging;
  }

  // Velocities from the last measured motion, over the time between the two scan ends.
  if (solved && have_stamp_) {
    const double dt_s = static_cast<double>(odometry.scan_end_stamp_ns - last_stamp_ns_) * 1e-9;
    if (dt_s > 0.0) {
      const Eigen::Matrix3d R_world_prev = pose.T_world_lidar.rotation() * odometry.T_prev_curr.rotation().transpose();
      v_world_mps_ = R_world_prev * odometry.T_prev_curr.translation() / dt_s;
      const Eigen::AngleAxisd rotation(odometry.T_prev_curr.rotation());
      w_lidar_radps_ = rotation.axis() * rotation.angle() / dt_s;
    }
  }
  if (first || solved) {
    have_stamp_ = true;
    last_stamp_ns_ = odometry.scan_end_stamp_ns;
  }
  pose.v_world_mps = v_world_mps_;
  pose.w_lidar_radps = w_lidar_radps_;
  return pose;
}

}  // namespace saloam::pipeline
