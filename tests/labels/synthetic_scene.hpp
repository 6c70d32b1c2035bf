#pragma once
// A synthetic HDL-64E-like scan for the labeller's unit tests: rays on a regular ring x azimuth
// grid, cast against a sloped ground plane and axis-aligned boxes (exact, no noise unless asked).

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "core/scan/scan.hpp"
#include "tests/support/lidar_points.hpp"

namespace saloam::test {

struct Box {
  Eigen::Vector3f min;
  Eigen::Vector3f max;
};

struct SyntheticScene {
  float ground_z_m = -1.73F;     ///< ground height under the sensor
  float slope_x = 0.0F;          ///< dz/dx of the ground plane
  std::vector<Box> boxes;
  int rings = 64;
  int columns = 1800;
  float min_elevation_deg = -24.8F;
  float max_elevation_deg = 2.0F;
  float max_range_m = 80.0F;
  float noise_m = 0.0F;          ///< range noise (normal), m; seeded, libstdc++'s normal_distribution
};

/// Index of the box a point lies on (within 1 mm), -1 for ground or none.
inline int box_of(const SyntheticScene& scene, const LidarPoint& p) {
  for (std::size_t b = 0; b < scene.boxes.size(); ++b) {
    const Box& box = scene.boxes[b];
    if (p.x_m >= box.min.x() - 1e-3F && p.x_m <= box.max.x() + 1e-3F && p.y_m >= box.min.y() - 1e-3F &&
        p.y_m <= box.max.y() + 1e-3F && p.z_m >= box.min.z() - 1e-3F && p.z_m <= box.max.z() + 1e-3F) {
      return static_cast<int>(b);
    }
  }
  return -1;
}

inline Scan render(const SyntheticScene& scene, std::uint64_t seed = 1) {
  Scan scan;
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> noise(0.0F, scene.noise_m > 0.0F ? scene.noise_m : 1.0F);
  constexpr float kDeg = std::numbers::pi_v<float> / 180.0F;
  for (int r = 0; r < scene.rings; ++r) {
    const float el = (scene.min_elevation_deg + (scene.max_elevation_deg - scene.min_elevation_deg) *
                                                    static_cast<float>(r) / static_cast<float>(scene.rings - 1)) *
                     kDeg;
    for (int c = 0; c < scene.columns; ++c) {
      const float az = 2.0F * std::numbers::pi_v<float> * (static_cast<float>(c) + 0.5F) / static_cast<float>(scene.columns);
      const Eigen::Vector3f d(std::cos(el) * std::cos(az), -std::cos(el) * std::sin(az), std::sin(el));
      float t_best = std::numeric_limits<float>::infinity();
      // Ground: z = ground_z + slope_x * x.
      const float den = d.z() - scene.slope_x * d.x();
      if (den < 0.0F) t_best = scene.ground_z_m / den;
      for (const Box& box : scene.boxes) {
        float t0 = 0.0F, t1 = std::numeric_limits<float>::infinity();
        for (int k = 0; k < 3; ++k) {
          if (std::fabs(d[k]) < 1e-9F) {
            if (0.0F < box.min[k] || 0.0F > box.max[k]) t0 = std::numeric_limits<float>::infinity();
            continue;
          }
          float a = box.min[k] / d[k], b = box.max[k] / d[k];
          if (a > b) std::swap(a, b);
          t0 = std::max(t0, a);
          t1 = std::min(t1, b);
        }
        if (t0 <= t1 && t0 > 0.0F) t_best = std::min(t_best, t0);
      }
      if (!(t_best < scene.max_range_m)) continue;
      const float t = scene.noise_m > 0.0F ? t_best + noise(rng) : t_best;
      LidarPoint p;
      p.x_m = d.x() * t;
      p.y_m = d.y() * t;
      p.z_m = d.z() * t;
      p.range_m = t;
      p.intensity = 50.0F;
      p.azimuth_cdeg = static_cast<std::uint16_t>(std::lround(az / kDeg * 100.0F) % 36000);
      p.ring = static_cast<std::uint8_t>(r);
      p.laser_id = static_cast<std::uint8_t>(r);
      scan.points.push_back(p);
    }
  }
  return scan;
}

}  // namespace saloam::test
