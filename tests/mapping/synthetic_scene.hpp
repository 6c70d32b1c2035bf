#pragma once
// A synthetic street for mapping and pipeline tests: ground, building boxes with recesses,
// poles, parked and moving vehicles, seen by an ideal 64-ring LiDAR (analytic ray casting).
// Known geometry and known motion, so that poses and ghosts can be checked exactly. Scans are
// motion-compensated like KITTI's (no per-point times): deskew off.

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "core/scan/scan.hpp"

namespace saloam::test {

struct Box {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  std::uint32_t label = 0;  ///< SemanticKITTI word
};

struct Pole {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius_m = 0.15;
  double height_m = 6.0;
  std::uint32_t label = 0;
};

/// A box moving at constant velocity from its position at time 0.
struct Mover {
  Box box;
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  std::uint32_t static_label = 0;  ///< what a labeller without motion says ("car")
};

/// The cross street of Scene::street, along y.
inline constexpr double kCrossStreetBegin = 34.0;
inline constexpr double kCrossStreetEnd = 48.0;

struct Scene {
  std::uint32_t ground_label = 40;  // road
  std::vector<Box> boxes;
  std::vector<Pole> poles;
  std::vector<Mover> movers;

  /// A street along +x from x = -60 to length_m + 30, closed there by a facade: facades on both
  /// sides with recesses and gaps, a cross street, poles, parked cars; no movers.
  static Scene street(double length_m, std::uint64_t seed);
  /// Adds traffic: a car alongside at `ego_speed_mps`, one ahead and faster, one oncoming, one
  /// on the cross street.
  void add_traffic(double ego_speed_mps);
};

struct Sensor {
  int rings = 64;
  double min_elevation_deg = -24.8;
  double max_elevation_deg = 2.0;
  int azimuth_steps = 1800;
  double min_range_m = 1.0;
  double max_range_m = 100.0;
  double range_noise_m = 0.0;  ///< Gaussian sigma (std::normal_distribution: libstdc++ only)
};

struct RenderedScan {
  Scan scan;
  std::vector<std::uint32_t> truth;          ///< ground truth: moving objects carry moving ids (252)
  std::vector<std::uint32_t> without_motion; ///< what a labeller without motion says (movers: 10)
};

/// Casts every ray from the sensor at T_world_lidar at time `time_s` (movers placed there).
RenderedScan render(const Scene& scene, const Eigen::Isometry3d& T_world_lidar, double time_s, const Sensor& sensor,
                    std::uint64_t sequence, std::mt19937_64* noise = nullptr);

/// A gently curving drive along the street: x = speed * t, yaw = yaw_rate * t, z = 1.73 m.
Eigen::Isometry3d drive_pose(double time_s, double speed_mps, double yaw_rate_radps);

}  // namespace saloam::test
