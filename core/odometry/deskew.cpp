#include "core/odometry/deskew.hpp"

namespace saloam::odometry {

SweepMotion::SweepMotion(const Eigen::Isometry3d& T_start_end)
    : q_(T_start_end.rotation()), t_(T_start_end.translation()), q_end_start_(q_.conjugate()) {
  // The constants of Eigen's slerp from the identity (QuaternionBase::slerp, Eigen 3.4).
  const double d = Eigen::Quaterniond::Identity().dot(q_);
  const double abs_d = std::abs(d);
  nearly_identity_ = abs_d >= 1.0 - std::numeric_limits<double>::epsilon();
  negative_dot_ = d < 0.0;
  if (!nearly_identity_) {
    theta_ = std::acos(abs_d);
    sin_theta_ = std::sin(theta_);
  }
}

void reproject_to_sweep_end(std::span<const features::FeaturePoint> points, const Eigen::Isometry3d& T_start_end,
                            bool use_time, std::vector<features::FeaturePoint>& out) {
  const SweepMotion motion(T_start_end);
  for (const auto& point : points) {
    features::FeaturePoint& moved = out.emplace_back(point);
    moved.sweep_fraction = 1.0F;
    if (!use_time) continue;
    const Eigen::Vector3d p_end = motion.to_end(Eigen::Vector3d(point.x_m, point.y_m, point.z_m), point.sweep_fraction);
    moved.x_m = static_cast<float>(p_end.x());
    moved.y_m = static_cast<float>(p_end.y());
    moved.z_m = static_cast<float>(p_end.z());
  }
}

}  // namespace saloam::odometry
