#pragma once
// Rules that name a segment from its shape: thresholds on extent, height above the ground,
// verticality, PCA shape and surface texture. Every threshold is a field of ClassifierConfig.

#include <cstdint>

#include "core/labeller/segment_features.hpp"

namespace saloam::labeller {

struct ClassifierConfig {
  int min_points = 4;                    ///< smaller segments: other-object (or outlier if isolated)
  // Pole-like: thin, tall and vertical.
  float pole_max_width_m = 0.7F;         ///< horizontal extent (both axes)
  float pole_min_span_m = 1.0F;          ///< height_max - height_min
  float pole_min_verticality = 0.85F;    ///< |principal.z|
  float pole_max_foot_m = 1.0F;          ///< lowest point above the ground
  float trunk_min_intensity = 70.0F;     ///< bark returns brighter than painted metal (KITTI 0..255)
  // Traffic sign: a small plate above head height.
  float sign_min_height_m = 1.8F;        ///< lowest point above the ground
  float sign_max_extent_m = 1.5F;
  // Vehicles.
  float car_min_length_m = 1.5F;         ///< a partly seen car is still longer than this
  float car_max_length_m = 6.0F;
  float car_max_width_m = 2.8F;
  float car_min_width_m = 0.2F;          ///< even a car's side bulges this much; a fence is thinner
  float car_min_top_m = 0.8F;            ///< highest point above the ground
  float car_max_top_m = 2.1F;
  float truck_max_length_m = 14.0F;
  float truck_min_width_m = 1.6F;        ///< a truck shows its end as well as its side
  float truck_min_top_m = 2.5F;
  float truck_max_top_m = 4.2F;
  float vehicle_max_foot_m = 0.7F;       ///< lowest point above the ground
  float vehicle_max_rough_fraction = 0.3F;  ///< more rough points than this: foliage
  // Person: upright, small footprint.
  float person_max_extent_m = 1.2F;
  float person_min_top_m = 1.0F;
  float person_max_top_m = 2.1F;
  float person_max_foot_m = 0.4F;
  // Vegetation and structure by texture.
  float vegetation_min_rough_fraction = 0.15F;  ///< rough points of a vegetation segment (and more than smooth ones)
  float building_min_extent_m = 3.0F;    ///< horizontal length of a wall ...
  float building_min_top_m = 2.5F;       ///< ... or its height
  float building_max_normal_z = 0.4F;    ///< |normal.z| of a vertical surface
  float corner_min_span_m = 2.5F;        ///< or this tall (height_max - height_min) and more smooth than rough
  /// Far away (beyond ~60 m) the returns lie too far apart along a ring for a texture: neither
  /// smooth nor rough. A segment that tall and at least this long, with at most
  /// `untextured_max_fraction` of either texture, is a building (farm buildings off a highway,
  /// 16-21 m long, were other-object; far trees are single crowns, 3-5 m).
  float untextured_min_length_m = 8.0F;
  float untextured_max_fraction = 0.05F;
  float fence_max_top_m = 2.0F;
  float fence_max_width_m = 0.6F;
  float fence_max_smooth_fraction = 0.3F;  ///< a fence (mesh, slats) is not a smooth panel
};

/// SemanticKITTI id of a segment (never a ground class).
std::uint16_t classify_segment(const SegmentFeatures& f, const ClassifierConfig& config);

}  // namespace saloam::labeller
