#pragma once
// A point of the frame-to-map map: a voxel centroid in the world frame with the labels it came
// with and the stability score of the second dynamic filter.

#include <cstdint>

#include "core/semantic/semantic_class.hpp"

namespace saloam::map {

/// The two kinds of map cloud (A-LOAM's corner and surf maps).
enum class FeatureKind : std::uint8_t {
  kEdge = 0,   ///< less-sharp edge features, 0.4 m voxels (A-LOAM)
  kPlane = 1,  ///< less-flat planar features, 0.8 m voxels (A-LOAM)
};
inline constexpr std::size_t kFeatureKinds = 2;

struct MapPoint {
  float x_m = 0.0F;  ///< world frame
  float y_m = 0.0F;
  float z_m = 0.0F;
  /// Log-odds that the point is static structure (SuMa++'s stability): raised when a later scan
  /// sees it again, lowered when a scan sees through it or sees another label there; the point
  /// is deleted below the threshold of DynamicFilterConfig.
  float stability = 0.0F;
  std::uint32_t label = 0;        ///< SemanticKITTI word the pipeline's labels gave it (0 without labels)
  /// Ground-truth word of the scan point it came from (a simulator sidecar, SemanticKITTI .label),
  /// kept to count ghosts of moving objects; equal to `label` when no truth was given.
  std::uint32_t truth_label = 0;
  std::uint32_t first_scan = 0;   ///< pipeline index of the scan that created it
  std::uint16_t observations = 1; ///< scans whose points merged into this voxel (saturates)
  semantic::LabelGroup group = semantic::LabelGroup::kInvalid;  ///< kInvalid in geometric mode
  std::uint8_t flags = 0;         ///< MapPointFlags
};

enum MapPointFlags : std::uint8_t {
  kMapPointMovable = 1u << 0,  ///< a movable class (vehicle, human) or a movable-undecided point
};

}  // namespace saloam::map
