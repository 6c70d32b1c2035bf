#pragma once
// A pose as the two Ceres parameter blocks every solve here estimates: the rotation q (x y z w,
// Ceres' and Eigen's coefficient order, on EigenQuaternionManifold) and the translation t. The
// residuals (edge_residual.hpp, plane_residual.hpp) take them in this order.

#include <ceres/manifold.h>
#include <ceres/problem.h>

#include <Eigen/Geometry>

namespace saloam::residuals {

class PoseParameters {
 public:
  void set(const Eigen::Isometry3d& T) {
    const Eigen::Quaterniond q(T.rotation());
    q_[0] = q.x();
    q_[1] = q.y();
    q_[2] = q.z();
    q_[3] = q.w();
    for (int k = 0; k < 3; ++k) t_[k] = T.translation()[k];
  }
  /// As the solver left it (not normalised).
  Eigen::Quaterniond rotation() const { return Eigen::Quaterniond(q_[3], q_[0], q_[1], q_[2]); }
  Eigen::Vector3d translation() const { return Eigen::Vector3d(t_[0], t_[1], t_[2]); }

  /// Adds both blocks to `problem`, q on the quaternion manifold this object owns (the problem
  /// must not take ownership of manifolds: Problem::Options::manifold_ownership).
  void add_to(ceres::Problem& problem) {
    problem.AddParameterBlock(q_, 4, &manifold_);
    problem.AddParameterBlock(t_, 3);
  }
  double* q() { return q_; }
  double* t() { return t_; }

 private:
  double q_[4] = {0.0, 0.0, 0.0, 1.0};
  double t_[3] = {0.0, 0.0, 0.0};
  ceres::EigenQuaternionManifold manifold_;
};

}  // namespace saloam::residuals
