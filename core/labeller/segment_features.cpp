#include "core/labeller/segment_features.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

namespace saloam::labeller {

void SegmentFeatureExtractor::compute(const range_image::RangeImage& image, const Clusters& clusters,
                                      std::span<const float> height_m, std::span<const std::uint8_t> texture,
                                      std::vector<SegmentFeatures>& out) {
  const auto count = static_cast<std::size_t>(clusters.count);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  sums_.assign(count, Sums{});
  for (auto& s : sums_) {
    s.hmin = s.amin = s.bmin = kInf;
    s.hmax = s.amax = s.bmax = -kInf;
  }
  // Centre coordinates on the first point of each segment: moments of points tens of metres
  // away keep their precision.
  axis_.assign(count, Eigen::Vector2f::Zero());
  std::vector<Eigen::Vector3f>& origin = origin_;
  origin.assign(count, Eigen::Vector3f::Zero());
  std::vector<std::uint8_t>& seen = seen_;
  seen.assign(count, 0);
  for (std::uint32_t i : image.order()) {
    const std::int32_t seg = clusters.segment[i];
    if (seg < 0) continue;
    const auto k = static_cast<std::size_t>(seg);
    if (!seen[k]) {
      seen[k] = 1;
      origin[k] = Eigen::Vector3f(image.x(i), image.y(i), image.z(i));
    }
    Sums& s = sums_[k];
    const double x = image.x(i) - origin[k].x(), y = image.y(i) - origin[k].y(), z = image.z(i) - origin[k].z();
    s.n += 1;
    s.sx += x; s.sy += y; s.sz += z;
    s.sxx += x * x; s.syy += y * y; s.szz += z * z; s.sxy += x * y; s.sxz += x * z; s.syz += y * z;
    s.range += image.range_xy(i);
    s.intensity += image.intensity(i);
    s.smooth += texture[i] == kSmooth ? 1.0 : 0.0;
    s.rough += texture[i] == kRough ? 1.0 : 0.0;
    s.hmin = std::min(s.hmin, height_m[i]);
    s.hmax = std::max(s.hmax, height_m[i]);
  }

  out.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    const Sums& s = sums_[k];
    SegmentFeatures& f = out[k];
    f = SegmentFeatures{};
    f.count = static_cast<int>(s.n);
    if (s.n <= 0) continue;
    const double inv = 1.0 / s.n;
    const Eigen::Vector3d m(s.sx * inv, s.sy * inv, s.sz * inv);
    Eigen::Matrix3d c;
    c(0, 0) = s.sxx * inv - m.x() * m.x();
    c(1, 1) = s.syy * inv - m.y() * m.y();
    c(2, 2) = s.szz * inv - m.z() * m.z();
    c(0, 1) = c(1, 0) = s.sxy * inv - m.x() * m.y();
    c(0, 2) = c(2, 0) = s.sxz * inv - m.x() * m.z();
    c(1, 2) = c(2, 1) = s.syz * inv - m.y() * m.z();
    f.centroid = origin[k] + m.cast<float>();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(c, Eigen::ComputeEigenvectors);
    const Eigen::Vector3d ev = solver.eigenvalues().cwiseMax(0.0);  // ascending
    f.eigenvalues = Eigen::Vector3f(static_cast<float>(ev[2]), static_cast<float>(ev[1]), static_cast<float>(ev[0]));
    f.principal = solver.eigenvectors().col(2).cast<float>();
    f.normal = solver.eigenvectors().col(0).cast<float>();
    if (ev[2] > 0.0) {
      f.linearity = static_cast<float>((ev[2] - ev[1]) / ev[2]);
      f.planarity = static_cast<float>((ev[1] - ev[0]) / ev[2]);
      f.scattering = static_cast<float>(ev[0] / ev[2]);
    }
    f.height_min_m = s.hmin;
    f.height_max_m = s.hmax;
    f.range_m = static_cast<float>(s.range * inv);
    f.intensity = static_cast<float>(s.intensity * inv);
    f.smooth_fraction = static_cast<float>(s.smooth * inv);
    f.rough_fraction = static_cast<float>(s.rough * inv);
    // Main horizontal axis: the larger eigenvector of the xy covariance.
    const double a = c(0, 0), b = c(0, 1), d = c(1, 1);
    const double angle = 0.5 * std::atan2(2.0 * b, a - d);
    axis_[k] = Eigen::Vector2f(static_cast<float>(std::cos(angle)), static_cast<float>(std::sin(angle)));
  }

  // Horizontal extent: projections on the main axis and across it.
  for (std::uint32_t i : image.order()) {
    const std::int32_t seg = clusters.segment[i];
    if (seg < 0) continue;
    Sums& s = sums_[static_cast<std::size_t>(seg)];
    const Eigen::Vector2f& ax = axis_[static_cast<std::size_t>(seg)];
    const float pa = image.x(i) * ax.x() + image.y(i) * ax.y();
    const float pb = -image.x(i) * ax.y() + image.y(i) * ax.x();
    s.amin = std::min(s.amin, pa);
    s.amax = std::max(s.amax, pa);
    s.bmin = std::min(s.bmin, pb);
    s.bmax = std::max(s.bmax, pb);
  }
  for (std::size_t k = 0; k < count; ++k) {
    if (sums_[k].n <= 0) continue;
    out[k].length_m = sums_[k].amax - sums_[k].amin;
    out[k].width_m = sums_[k].bmax - sums_[k].bmin;
  }
}

}  // namespace saloam::labeller
