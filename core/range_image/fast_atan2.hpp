#pragma once
// atan2 to about 1e-5 rad for per-point azimuths and elevations: a fraction of the 3e-3 rad
// column width of a range image (the labeller's, and filter 2's visibility image in mapping),
// at a fraction of std::atan2's cost. A fixed sequence of float operations, no libm: the same
// bits on every build.

#include <algorithm>
#include <cmath>

namespace saloam::range_image {

/// atan2(y, x) in [-pi, pi], maximum error about 1e-5 rad; 0 for (0, 0).
inline float fast_atan2(float y, float x) {
  const float ax = std::fabs(x);
  const float ay = std::fabs(y);
  const float hi = std::max(ax, ay);
  if (hi == 0.0F) return 0.0F;
  const float a = std::min(ax, ay) / hi;  // tan of the angle folded into [0, pi/4]
  const float s = a * a;
  // Odd polynomial fit of atan(a) on [0, 1].
  float r = a * (0.99997726F + s * (-0.33262347F + s * (0.19354346F + s * (-0.11643287F + s * (0.05265332F + s * -0.01172120F)))));
  if (ay > ax) r = 1.57079637F - r;
  if (x < 0.0F) r = 3.14159274F - r;
  return y < 0.0F ? -r : r;
}

}  // namespace saloam::range_image
