#pragma once
// Deskew (METHOD.md section 3, A-LOAM's TransformToStart / TransformToEnd): a point fired at
// sweep fraction s is moved into the frame of the sweep start, or of the sweep end, for a
// sweep whose end pose in the start frame is T_start_end.

#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "core/features/feature_set.hpp"

namespace saloam::odometry {

/// The motion of one sweep, T_start_end, as A-LOAM interpolates it.
class SweepMotion {
 public:
  explicit SweepMotion(const Eigen::Isometry3d& T_start_end);
  /// slerp(I, q, s): Eigen's Quaternion::slerp, bit for bit, with the angle between I and q
  /// (an acos and a sin) taken once per sweep instead of once per point.
  Eigen::Quaterniond rotation_at(double s) const {
    double scale0 = 1.0 - s;
    double scale1 = s;
    if (!nearly_identity_) {
      scale0 = std::sin((1.0 - s) * theta_) / sin_theta_;
      scale1 = std::sin(s * theta_) / sin_theta_;
    }
    if (negative_dot_) scale1 = -scale1;
    return Eigen::Quaterniond(scale0 * Eigen::Quaterniond::Identity().coeffs() + scale1 * q_.coeffs());
  }
  /// p_start = slerp(I, q, s) p + s t.
  Eigen::Vector3d to_start(const Eigen::Vector3d& p, double s) const { return rotation_at(s) * p + s * t_; }
  /// p_end = T_start_end^-1 p_start.
  Eigen::Vector3d to_end(const Eigen::Vector3d& p, double s) const { return q_end_start_ * (to_start(p, s) - t_); }

 private:
  Eigen::Quaterniond q_;
  Eigen::Vector3d t_;
  Eigen::Quaterniond q_end_start_;
  bool nearly_identity_ = true;  // |<I, q>| >= 1 - eps: Eigen's slerp blends linearly
  bool negative_dot_ = false;
  double theta_ = 0.0;  // angle between I and q (half the rotation angle)
  double sin_theta_ = 0.0;
};

/// Appends `points` re-projected to the sweep end (sweep_fraction becomes 1) to `out`. With
/// `use_time` false every point is taken as fired at the end (a motion-compensated scan) and
/// copied unchanged.
void reproject_to_sweep_end(std::span<const features::FeaturePoint> points, const Eigen::Isometry3d& T_start_end,
                            bool use_time, std::vector<features::FeaturePoint>& out);

}  // namespace saloam::odometry
