#include "core/ground/plane_fit.hpp"

#include <Eigen/Eigenvalues>

namespace saloam::ground {

void Moments::add(const Moments& o) {
  n += o.n;
  sx += o.sx; sy += o.sy; sz += o.sz;
  sxx += o.sxx; syy += o.syy; szz += o.szz; sxy += o.sxy; sxz += o.sxz; syz += o.syz;
}

Eigen::Vector3d Moments::mean() const {
  if (n <= 0.0) return Eigen::Vector3d::Zero();
  return Eigen::Vector3d(sx, sy, sz) / n;
}

Eigen::Matrix3d Moments::covariance() const {
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  if (n <= 0.0) return c;
  const Eigen::Vector3d m = mean();
  const double den = n > 1.0 ? n - 1.0 : 1.0;
  c(0, 0) = (sxx - n * m.x() * m.x()) / den;
  c(1, 1) = (syy - n * m.y() * m.y()) / den;
  c(2, 2) = (szz - n * m.z() * m.z()) / den;
  c(0, 1) = c(1, 0) = (sxy - n * m.x() * m.y()) / den;
  c(0, 2) = c(2, 0) = (sxz - n * m.x() * m.z()) / den;
  c(1, 2) = c(2, 1) = (syz - n * m.y() * m.z()) / den;
  return c;
}

Plane fit_plane(const Moments& m) {
  Plane plane;
  plane.count = static_cast<int>(m.n);
  const Eigen::Vector3d mean = m.mean();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(m.covariance(), Eigen::ComputeEigenvectors);
  Eigen::Vector3d n = solver.eigenvectors().col(0);
  if (n.z() < 0.0) n = -n;
  plane.normal = n.normalized().cast<float>();
  plane.mean = mean.cast<float>();
  plane.eigenvalues = solver.eigenvalues().cwiseMax(0.0).cast<float>();
  plane.d = -plane.normal.dot(plane.mean);
  return plane;
}

}  // namespace saloam::ground
