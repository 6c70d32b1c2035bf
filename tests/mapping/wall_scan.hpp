#pragma once
// A sensor at the origin facing a wall x = wall_x, for the tests of the visibility image and of
// the second dynamic filter. With `timed`, the sensor moves by T_start_end during the sweep
// (A-LOAM's interpolation) and each point is given in the sensor frame at its firing time.

#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "core/odometry/se3.hpp"
#include "core/scan/scan.hpp"

namespace saloam::test {

inline constexpr int kWallRings = 32;

inline double wall_ring_elevation(int ring) { return (-20.0 + 0.7 * ring) * std::numbers::pi / 180.0; }

inline Scan wall_scan(double wall_x, std::uint32_t label, std::vector<std::uint32_t>& labels,
                      const Eigen::Isometry3d& T_start_end = Eigen::Isometry3d::Identity(), bool timed = false) {
  Scan scan;
  scan.duration_ns = timed ? 100'000'000U : 0U;
  labels.clear();
  const int steps = 1200;
  for (int step = 0; step < steps; ++step) {
    const double s = (step + 0.5) / steps;
    const double azimuth = std::numbers::pi - 2.0 * std::numbers::pi * s;
    const Eigen::Isometry3d T_start_fire =
        timed ? odometry::interpolate_in_sweep(T_start_end, s) : Eigen::Isometry3d::Identity();
    for (int ring = 0; ring < kWallRings; ++ring) {
      const double e = wall_ring_elevation(ring);
      const Eigen::Vector3d d_fire(std::cos(e) * std::cos(azimuth), std::cos(e) * std::sin(azimuth), std::sin(e));
      const Eigen::Vector3d o = T_start_fire.translation();
      const Eigen::Vector3d d = T_start_fire.rotation() * d_fire;
      if (d.x() <= 0.05) continue;
      const double t = (wall_x - o.x()) / d.x();
      if (t > 100.0) continue;
      LidarPoint p;
      const Eigen::Vector3d q = t * d_fire;
      p.x_m = static_cast<float>(q.x());
      p.y_m = static_cast<float>(q.y());
      p.z_m = static_cast<float>(q.z());
      p.ring = static_cast<std::uint8_t>(ring);
      p.time_offset_ns = timed ? static_cast<std::uint32_t>(s * 1e8) : 0U;
      scan.points.push_back(p);
      labels.push_back(label);
    }
  }
  return scan;
}

}  // namespace saloam::test
