#pragma once
// A-LOAM's tests on the 5 nearest map points of a feature (METHOD.md section 4, step 4):
// a line when the scatter is elongated, a plane when the points fit one.

#include <array>
#include <optional>

#include <Eigen/Geometry>

namespace saloam::mapping {

inline constexpr std::size_t kFitPoints = 5;
using FitPoints = std::array<Eigen::Vector3d, kFitPoints>;

struct FitConfig {
  double line_eigen_ratio = 3.0;     ///< line if the largest scatter eigenvalue > this x the second (A-LOAM)
  double line_half_length_m = 0.1;   ///< the residual's two points: centroid +- this x direction (A-LOAM), m
  double plane_max_distance_m = 0.2; ///< plane valid if every point is within this of it (A-LOAM), m
};

struct Line {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  ///< centroid + half_length * direction
  Eigen::Vector3d b = Eigen::Vector3d::Zero();  ///< centroid - half_length * direction
};

struct Plane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();  ///< unit normal
  double d = 0.0;     ///< the plane is n . x + d = 0
};

// Line: centroid c of the points, scatter S = sum (p - c)(p - c)^T, eigenvalues l0 <= l1 <= l2
// and unit eigenvector u of l2. The points lie along a line when l2 > ratio * l1; the residual
// then uses the two points c +- h u (EdgeResidual), whose distance is the point-to-line distance.
std::optional<Line> fit_line(const FitPoints& points, const FitConfig& config);

// Plane (A-LOAM): least squares of n' . x = -1 over the points (5 x 3, QR), so n = n' / |n'| and
// d = 1 / |n'|; valid when |n . p + d| <= max distance for every point. The fit is done in
// coordinates relative to `origin` (pass the sensor position): A-LOAM fits in world coordinates,
// where a plane through the world origin has no such form; no observed plane passes through
// the sensor (it would be seen edge-on), so this fit is always well posed. The plane returned is
// in world coordinates.
std::optional<Plane> fit_plane(const FitPoints& points, const Eigen::Vector3d& origin, const FitConfig& config);

}  // namespace saloam::mapping
