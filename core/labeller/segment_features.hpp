#pragma once
// Shape of each segment: PCA of its points (linearity, planarity, scattering, directions),
// height above the local ground, horizontal extent, range and intensity.

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/labeller/range_clustering.hpp"
#include "core/range_image/range_image.hpp"
#include "core/scan/scan.hpp"

namespace saloam::labeller {

struct SegmentFeatures {
  int count = 0;
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  Eigen::Vector3f eigenvalues = Eigen::Vector3f::Zero();  ///< covariance, descending, m^2
  Eigen::Vector3f principal = Eigen::Vector3f::UnitX();   ///< direction of the largest eigenvalue
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();      ///< direction of the smallest
  float linearity = 0.0F;   ///< (l1 - l2) / l1
  float planarity = 0.0F;   ///< (l2 - l3) / l1
  float scattering = 0.0F;  ///< l3 / l1
  float height_min_m = 0.0F;  ///< lowest point above the local ground
  float height_max_m = 0.0F;  ///< highest point above the local ground
  float length_m = 0.0F;      ///< horizontal extent along the main horizontal axis
  float width_m = 0.0F;       ///< horizontal extent across it
  float range_m = 0.0F;       ///< mean horizontal range
  float intensity = 0.0F;     ///< mean intensity, 0..255
  float smooth_fraction = 0.0F;  ///< points whose texture is kSmooth
  float rough_fraction = 0.0F;   ///< points whose texture is kRough
};

/// Surface texture of a point, from its ring roughness.
enum Texture : std::uint8_t { kTextureUnknown = 0, kSmooth = 1, kRough = 2 };

/// Computes the features of every segment; storage is reused across scans.
class SegmentFeatureExtractor {
 public:
  void compute(const range_image::RangeImage& image, const Clusters& clusters, std::span<const float> height_m,
               std::span<const std::uint8_t> texture, std::vector<SegmentFeatures>& out);

 private:
  struct Sums {
    double n = 0, sx = 0, sy = 0, sz = 0, sxx = 0, syy = 0, szz = 0, sxy = 0, sxz = 0, syz = 0;
    double range = 0, intensity = 0, smooth = 0, rough = 0;
    float hmin = 0, hmax = 0;
    float amin = 0, amax = 0, bmin = 0, bmax = 0;
  };
  std::vector<Sums> sums_;
  std::vector<Eigen::Vector2f> axis_;
  std::vector<Eigen::Vector3f> origin_;
  std::vector<std::uint8_t> seen_;
};

}  // namespace saloam::labeller
