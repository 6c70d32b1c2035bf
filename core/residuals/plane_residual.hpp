#pragma once
// Point-to-plane residual of a planar feature (A-LOAM's LidarPlaneFactor / LidarPlaneNormFactor).

#include <ceres/autodiff_cost_function.h>
#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "core/residuals/interpolated_pose.hpp"

namespace saloam::residuals {

// Point p of the current scan, fired at sweep fraction s; a plane of the reference with unit
// normal n and offset d (the plane is n . x + d = 0). With p' = slerp(I, q, s) p + s t,
//
//   r = n . p' + d,
//
// the signed distance from p' to the plane. Through three reference points j, l, m:
// n = unit((j - l) x (j - m)), d = -n . j, so r = (p' - j) . n.
// Parameters: q (4, Eigen order x y z w, on EigenQuaternionManifold), t (3), metres.
// Jacobian (s = 1, analytic): dr/dp' = n^T, so dr/dt = n^T and dr/dq = n^T dp'/dq
// (rigid_transform). For s < 1, automatic differentiation.
struct PlaneResidual {
  PlaneResidual(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double d, double s)
      : p_(p), n_(n), d_(d), s_(s) {}

  template <typename T>
  bool operator()(const T* q, const T* t, T* residual) const {
    const Eigen::Matrix<T, 3, 1> p_ref = interpolated_transform(q, t, s_, p_);
    residual[0] = n_.cast<T>().dot(p_ref) + T(d_);
    return true;
  }

  /// The plane n . x + d = 0 (|n| = 1) through j, l, m (not collinear).
  static void through(const Eigen::Vector3d& j, const Eigen::Vector3d& l, const Eigen::Vector3d& m,
                      Eigen::Vector3d& n, double& d) {
    n = (j - l).cross(j - m).normalized();
    d = -n.dot(j);
  }
  /// Plane through j, l, m (not collinear).
  static ceres::CostFunction* Create(const Eigen::Vector3d& p, const Eigen::Vector3d& j, const Eigen::Vector3d& l,
                                     const Eigen::Vector3d& m, double s = 1.0) {
    Eigen::Vector3d n;
    double d = 0.0;
    through(j, l, m, n, d);
    return Create(p, n, d, s);
  }
  /// Plane n . x + d = 0, |n| = 1.
  static ceres::CostFunction* Create(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double d, double s = 1.0);

 private:
  Eigen::Vector3d p_;
  Eigen::Vector3d n_;
  double d_;
  double s_;
};

/// The s = 1 case with the analytic Jacobian above (the hot path: every rigid solve).
class RigidPlaneResidual final : public ceres::SizedCostFunction<1, 4, 3> {
 public:
  RigidPlaneResidual(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double d) : p_(p), n_(n), d_(d) {}
  /// Another point and plane, in place (CostFunctionPool).
  void reset(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double d) {
    p_ = p;
    n_ = n;
    d_ = d;
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    Eigen::Matrix<double, 3, 4, Eigen::RowMajor> dp_dq;
    const bool want_q = jacobians != nullptr && jacobians[0] != nullptr;
    const Eigen::Vector3d p_ref = rigid_transform(parameters[0], parameters[1], p_, want_q ? &dp_dq : nullptr);
    residuals[0] = n_.dot(p_ref) + d_;
    if (jacobians == nullptr) return true;
    if (want_q) {
      Eigen::Map<Eigen::Matrix<double, 1, 4>> dr_dq(jacobians[0]);
      dr_dq = n_.transpose() * dp_dq;
    }
    if (jacobians[1] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 1, 3>> dr_dt(jacobians[1]);
      dr_dt = n_.transpose();
    }
    return true;
  }

 private:
  Eigen::Vector3d p_;
  Eigen::Vector3d n_;
  double d_;
};

inline ceres::CostFunction* PlaneResidual::Create(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double d,
                                                  double s) {
  if (s >= 1.0) return new RigidPlaneResidual(p, n, d);
  return new ceres::AutoDiffCostFunction<PlaneResidual, 1, 4, 3>(new PlaneResidual(p, n, d, s));
}

}  // namespace saloam::residuals
