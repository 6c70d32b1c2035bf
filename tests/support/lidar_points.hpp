#pragma once
// Points for tests that build scans by hand.

#include <cstdint>

#include "core/scan/lidar_point.hpp"

namespace saloam::test {

/// One return at (x, y, z) on `ring`, the rest of the point left at its defaults.
inline LidarPoint point_at(float x, float y, float z, std::uint8_t ring = 0) {
  LidarPoint p;
  p.x_m = x;
  p.y_m = y;
  p.z_m = z;
  p.ring = ring;
  return p;
}

}  // namespace saloam::test
