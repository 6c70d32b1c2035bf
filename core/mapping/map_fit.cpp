#include "core/mapping/map_fit.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

namespace saloam::mapping {

std::optional<Line> fit_line(const FitPoints& points, const FitConfig& config) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(kFitPoints);
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : points) scatter.noalias() += (p - centroid) * (p - centroid).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(scatter);  // closed form for 3 x 3; eigenvalues ascending
  const Eigen::Vector3d& eigenvalues = solver.eigenvalues();
  if (!(eigenvalues[2] > config.line_eigen_ratio * eigenvalues[1])) return std::nullopt;
  const Eigen::Vector3d direction = solver.eigenvectors().col(2);
  return Line{centroid + config.line_half_length_m * direction, centroid - config.line_half_length_m * direction};
}

std::optional<Plane> fit_plane(const FitPoints& points, const Eigen::Vector3d& origin, const FitConfig& config) {
  Eigen::Matrix<double, kFitPoints, 3> A;
  for (std::size_t i = 0; i < kFitPoints; ++i) A.row(static_cast<Eigen::Index>(i)) = (points[i] - origin).transpose();
  const Eigen::Matrix<double, kFitPoints, 1> b = -Eigen::Matrix<double, kFitPoints, 1>::Ones();
  const Eigen::Vector3d normal = A.colPivHouseholderQr().solve(b);
  const double length = normal.norm();
  if (!(length > 0.0) || !std::isfinite(length)) return std::nullopt;
  Plane plane;
  plane.n = normal / length;
  const double d_local = 1.0 / length;  // n . (x - origin) + d_local = 0
  for (const auto& p : points) {
    if (std::fabs(plane.n.dot(p - origin) + d_local) > config.plane_max_distance_m) return std::nullopt;
  }
  plane.d = d_local - plane.n.dot(origin);
  return plane;
}

}  // namespace saloam::mapping
