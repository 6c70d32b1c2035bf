#pragma once
// Least-squares plane of a point set from its first and second moments (PCA): the normal is
// the eigenvector of the smallest covariance eigenvalue.

#include <Eigen/Core>

namespace saloam::ground {

/// Running sums of a point set; double, so that the centred covariance keeps its digits.
struct Moments {
  double n = 0.0;
  double sx = 0.0, sy = 0.0, sz = 0.0;
  double sxx = 0.0, syy = 0.0, szz = 0.0, sxy = 0.0, sxz = 0.0, syz = 0.0;

  void add(float x, float y, float z) {
    n += 1.0;
    sx += x; sy += y; sz += z;
    sxx += static_cast<double>(x) * x; syy += static_cast<double>(y) * y; szz += static_cast<double>(z) * z;
    sxy += static_cast<double>(x) * y; sxz += static_cast<double>(x) * z; syz += static_cast<double>(y) * z;
  }
  void add(const Moments& o);
  Eigen::Vector3d mean() const;
  /// Sample covariance (divides by n - 1; by 1 for a single point).
  Eigen::Matrix3d covariance() const;
};

/// Plane n . p + d = 0 with n pointing up (n.z >= 0), unit length.
struct Plane {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  float d = 0.0F;
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  /// Covariance eigenvalues, ascending: [0] is the flatness (variance along the normal).
  Eigen::Vector3f eigenvalues = Eigen::Vector3f::Zero();
  int count = 0;

  float signed_distance(float x, float y, float z) const { return normal.x() * x + normal.y() * y + normal.z() * z + d; }
  /// Height of the plane at (x, y); -d for a vertical plane. Inline: the ground's per-point
  /// loops call it.
  float height_at(float x, float y) const {
    if (normal.z() < 1e-3F) return -d;
    return -(normal.x() * x + normal.y() * y + d) / normal.z();
  }
};

/// The PCA plane of the moments (count must be >= 1).
Plane fit_plane(const Moments& m);

}  // namespace saloam::ground
