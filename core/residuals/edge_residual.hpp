#pragma once
// Point-to-line residual of an edge feature (A-LOAM's LidarEdgeFactor).

#include <ceres/autodiff_cost_function.h>
#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "core/residuals/interpolated_pose.hpp"

namespace saloam::residuals {

// Point p of the current scan, fired at sweep fraction s; a line of the reference through
// a and b. With p' = slerp(I, q, s) p + s t the point in the reference frame,
//
//   r = ((p' - a) x (p' - b)) / |a - b|,
//
// a 3-vector whose norm is the distance from p' to the line: |(p' - a) x (p' - b)| is twice
// the area of the triangle (p', a, b), and |a - b| its base. The direction of r is the normal
// of that triangle, so r is zero exactly when p' lies on the line.
// Parameters: q (4, Eigen order x y z w, on EigenQuaternionManifold), t (3), metres.
// Jacobian (s = 1, analytic): with u = p' - a, w = p' - b, d(u x w) = du x w + u x dw and
// du = dw = dp', so dr/dp' = [u - w]x / |a - b| = [b - a]x / |a - b|; dr/dt = dr/dp',
// dr/dq = dr/dp' dp'/dq (rigid_transform). For s < 1, automatic differentiation.
struct EdgeResidual {
  EdgeResidual(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double s)
      : p_(p), a_(a), b_(b), inverse_length_(1.0 / (a - b).norm()), s_(s) {}

  template <typename T>
  bool operator()(const T* q, const T* t, T* residual) const {
    const Eigen::Matrix<T, 3, 1> p_ref = interpolated_transform(q, t, s_, p_);
    const Eigen::Matrix<T, 3, 1> area = (p_ref - a_.cast<T>()).cross(p_ref - b_.cast<T>());
    for (int k = 0; k < 3; ++k) residual[k] = area[k] * T(inverse_length_);
    return true;
  }

  /// a and b must differ.
  static ceres::CostFunction* Create(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                     double s = 1.0);

 private:
  Eigen::Vector3d p_;
  Eigen::Vector3d a_;
  Eigen::Vector3d b_;
  double inverse_length_;
  double s_;
};

/// The s = 1 case with the analytic Jacobian above (the hot path: every rigid solve).
class RigidEdgeResidual final : public ceres::SizedCostFunction<3, 4, 3> {
 public:
  RigidEdgeResidual(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) { reset(p, a, b); }
  /// Another point and line, in place (CostFunctionPool).
  void reset(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    p_ = p;
    a_ = a;
    b_ = b;
    inverse_length_ = 1.0 / (a - b).norm();
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    Eigen::Matrix<double, 3, 4, Eigen::RowMajor> dp_dq;
    const bool want_q = jacobians != nullptr && jacobians[0] != nullptr;
    const Eigen::Vector3d p_ref = rigid_transform(parameters[0], parameters[1], p_, want_q ? &dp_dq : nullptr);
    Eigen::Map<Eigen::Vector3d> r(residuals);
    r = (p_ref - a_).cross(p_ref - b_) * inverse_length_;
    if (jacobians == nullptr) return true;
    const Eigen::Vector3d d = (b_ - a_) * inverse_length_;
    Eigen::Matrix3d dr_dp;
    dr_dp << 0.0, -d.z(), d.y(), d.z(), 0.0, -d.x(), -d.y(), d.x(), 0.0;
    if (want_q) {
      Eigen::Map<Eigen::Matrix<double, 3, 4, Eigen::RowMajor>> dr_dq(jacobians[0]);
      dr_dq = dr_dp * dp_dq;
    }
    if (jacobians[1] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> dr_dt(jacobians[1]);
      dr_dt = dr_dp;
    }
    return true;
  }

 private:
  Eigen::Vector3d p_;
  Eigen::Vector3d a_;
  Eigen::Vector3d b_;
  double inverse_length_;
};

inline ceres::CostFunction* EdgeResidual::Create(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                                 const Eigen::Vector3d& b, double s) {
  if (s >= 1.0) return new RigidEdgeResidual(p, a, b);
  return new ceres::AutoDiffCostFunction<EdgeResidual, 3, 4, 3>(new EdgeResidual(p, a, b, s));
}

}  // namespace saloam::residuals
