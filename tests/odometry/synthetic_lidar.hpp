#pragma once
// A ray-cast LiDAR in a scene of labelled planes and vertical poles, firing column by column
// like a spinning sensor (every point keeps its firing time), for tests that need ground
// truth: deskew, degeneracy, odometry on known motion.

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "core/odometry/se3.hpp"
#include "core/scan/scan.hpp"
#include "core/semantic/semantic_class.hpp"

namespace saloam::test {

struct Scene {
  struct Plane {
    Eigen::Vector3d n;  ///< unit normal; the plane is n . x + d = 0
    double d;
    std::uint16_t label;
  };
  struct Pole {
    Eigen::Vector2d xy;
    double radius_m;
    double top_z_m;
    std::uint16_t label;
  };
  std::vector<Plane> planes;
  std::vector<Pole> poles;

  /// Nearest hit along origin + t dir (|dir| = 1), t in (0.5, max_range].
  bool cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range, double& t_hit,
            std::uint16_t& label) const {
    t_hit = max_range;
    bool hit = false;
    for (const auto& plane : planes) {
      const double along = plane.n.dot(dir);
      if (std::abs(along) < 1e-12) continue;
      const double t = -(plane.n.dot(origin) + plane.d) / along;
      if (t > 0.5 && t < t_hit) t_hit = t, label = plane.label, hit = true;
    }
    for (const auto& pole : poles) {
      // |(o + t d).xy - c| = r: a quadratic in t.
      const Eigen::Vector2d o = origin.head<2>() - pole.xy, d = dir.head<2>();
      const double a = d.squaredNorm(), b = 2.0 * o.dot(d), c = o.squaredNorm() - pole.radius_m * pole.radius_m;
      const double disc = b * b - 4.0 * a * c;
      if (a < 1e-12 || disc < 0.0) continue;
      const double t = (-b - std::sqrt(disc)) / (2.0 * a);
      if (t > 0.5 && t < t_hit && origin.z() + t * dir.z() < pole.top_z_m) t_hit = t, label = pole.label, hit = true;
    }
    return hit;
  }

  /// Distance from a world point to the nearest surface (planes unbounded, pole mantles).
  double distance(const Eigen::Vector3d& p) const {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& plane : planes) best = std::min(best, std::abs(plane.n.dot(p) + plane.d));
    for (const auto& pole : poles) best = std::min(best, std::abs((p.head<2>() - pole.xy).norm() - pole.radius_m));
    return best;
  }
};

inline constexpr double kSensorHeightM = 1.73;

/// Ground, four walls 50 x 30 m around the origin, and poles: constrains every direction.
inline Scene box_room() {
  Scene scene;
  scene.planes = {{{0, 0, 1}, kSensorHeightM, semantic::kRoad},
                  {{1, 0, 0}, 25.0, semantic::kBuilding},
                  {{-1, 0, 0}, 25.0, semantic::kBuilding},
                  {{0, 1, 0}, 15.0, semantic::kBuilding},
                  {{0, -1, 0}, 15.0, semantic::kFence}};
  for (const auto& [x, y] : {std::pair{8.0, 5.0}, {-6.0, -7.0}, {12.0, -4.0}, {-10.0, 6.0}, {3.0, 9.0}, {18.0, 8.0}}) {
    scene.poles.push_back({{x, y}, 0.15, 4.0, semantic::kPole});
  }
  return scene;
}

/// Ground and two parallel walls along x, 8 m apart: nothing constrains x.
inline Scene corridor() {
  Scene scene;
  scene.planes = {{{0, 0, 1}, kSensorHeightM, semantic::kRoad},
                  {{0, 1, 0}, 4.0, semantic::kBuilding},
                  {{0, -1, 0}, 4.0, semantic::kBuilding}};
  return scene;
}

struct SimulatedLidar {
  int rings = 64;
  double lowest_deg = -24.8;
  double highest_deg = 2.0;
  int columns = 1800;                     ///< firings per revolution (0.2 deg)
  std::uint32_t duration_ns = 100'000'000;
  double max_range_m = 100.0;
};

/// One revolution; `T_world_lidar(s)` is the sensor pose at sweep fraction s. Points are in
/// the LiDAR frame at their firing time, in firing order, with ring, azimuth and time; the
/// label of each point goes to `labels` (if given). The sensor turns clockwise from the rear.
inline Scan simulate_scan(const Scene& scene, const SimulatedLidar& lidar,
                          const std::function<Eigen::Isometry3d(double)>& T_world_lidar, std::uint64_t sequence,
                          std::vector<std::uint32_t>* labels = nullptr) {
  Scan scan;
  scan.sequence = sequence;
  scan.device_stamp_ns = static_cast<std::int64_t>(sequence) * lidar.duration_ns;
  scan.duration_ns = lidar.duration_ns;
  if (labels) labels->clear();
  for (int column = 0; column < lidar.columns; ++column) {
    const double s = static_cast<double>(column) / (lidar.columns - 1);
    const Eigen::Isometry3d T = T_world_lidar(s);
    const double azimuth = std::numbers::pi - 2.0 * std::numbers::pi * column / lidar.columns;
    for (int ring = 0; ring < lidar.rings; ++ring) {
      const double elevation = (lidar.lowest_deg + (lidar.highest_deg - lidar.lowest_deg) * ring / (lidar.rings - 1)) *
                               std::numbers::pi / 180.0;
      const Eigen::Vector3d d_lidar(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                                    std::sin(elevation));
      double range = 0.0;
      std::uint16_t label = 0;
      if (!scene.cast(T.translation(), T.rotation() * d_lidar, lidar.max_range_m, range, label)) continue;
      const Eigen::Vector3d p = range * d_lidar;
      LidarPoint& point = scan.points.emplace_back();
      point.x_m = static_cast<float>(p.x());
      point.y_m = static_cast<float>(p.y());
      point.z_m = static_cast<float>(p.z());
      point.range_m = static_cast<float>(range);
      point.time_offset_ns = static_cast<std::uint32_t>(std::llround(s * lidar.duration_ns));
      double clockwise_deg = -azimuth * 180.0 / std::numbers::pi;
      clockwise_deg -= 360.0 * std::floor(clockwise_deg / 360.0);
      point.azimuth_cdeg = static_cast<std::uint16_t>(std::lround(clockwise_deg * 100.0) % 36000);
      point.ring = static_cast<std::uint8_t>(ring);
      point.laser_id = static_cast<std::uint8_t>(ring);
      if (labels) labels->push_back(semantic::make_label(label));
    }
  }
  scan.packet_count = static_cast<std::uint32_t>(lidar.columns / 12);
  return scan;
}

/// One scan's motion in the odometry tests: 0.8 m forward and 1 degree of yaw.
inline Eigen::Isometry3d forward_and_turn() {
  odometry::Vector6d xi;
  xi << 0.8, 0.0, 0.0, 0.0, 0.0, 0.0174533;
  return odometry::se3_exp(xi);
}

/// A scan of box_room() with every firing at T_world_lidar (no motion within the sweep), at
/// 900 columns: the odometry tests' scene.
inline Scan box_room_scan(const Eigen::Isometry3d& T_world_lidar, std::uint64_t sequence) {
  SimulatedLidar lidar;
  lidar.columns = 900;
  return simulate_scan(box_room(), lidar, [&](double) { return T_world_lidar; }, sequence);
}

}  // namespace saloam::test
