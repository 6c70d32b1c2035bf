#include "core/labeller/segment_classifier.hpp"

#include <algorithm>
#include <cmath>

#include "core/semantic/semantic_class.hpp"

namespace saloam::labeller {

std::uint16_t classify_segment(const SegmentFeatures& f, const ClassifierConfig& c) {
  using namespace semantic;
  if (f.count < c.min_points) return kOtherObject;
  const float extent = std::max(f.length_m, f.width_m);
  const float span = f.height_max_m - f.height_min_m;
  const float verticality = std::fabs(f.principal.z());
  const bool vertical_surface = std::fabs(f.normal.z()) < c.building_max_normal_z;

  if (extent < c.pole_max_width_m && span > c.pole_min_span_m && verticality > c.pole_min_verticality &&
      f.height_min_m < c.pole_max_foot_m) {
    return f.intensity > c.trunk_min_intensity ? kTrunk : kPole;
  }
  if (f.height_min_m > c.sign_min_height_m && extent < c.sign_max_extent_m) return kTrafficSign;
  // Vehicles before vegetation: glass and dark paint scatter like leaves, a car's shape does not.
  const bool grounded = f.height_min_m < c.vehicle_max_foot_m;
  const bool not_foliage = f.rough_fraction < c.vehicle_max_rough_fraction;
  if (grounded && not_foliage && f.length_m > c.car_min_length_m && f.length_m < c.car_max_length_m &&
      f.width_m > c.car_min_width_m && f.width_m < c.car_max_width_m && f.height_max_m > c.car_min_top_m && f.height_max_m < c.car_max_top_m) {
    return kCar;
  }
  if (grounded && not_foliage && f.length_m > c.car_max_length_m && f.length_m < c.truck_max_length_m &&
      f.width_m > c.truck_min_width_m && f.width_m < c.car_max_width_m && f.height_max_m > c.truck_min_top_m &&
      f.height_max_m < c.truck_max_top_m) {
    return kTruck;
  }
  if (f.rough_fraction > c.vegetation_min_rough_fraction && f.rough_fraction > f.smooth_fraction) return kVegetation;
  if (f.height_min_m < c.person_max_foot_m && extent < c.person_max_extent_m && f.height_max_m > c.person_min_top_m &&
      f.height_max_m < c.person_max_top_m && verticality > c.pole_min_verticality) {
    return kPerson;
  }
  // Walls around a corner (an L, a whole house) have no single normal: tall and smooth suffices.
  const bool corner_walls = span > c.corner_min_span_m && f.smooth_fraction > f.rough_fraction;
  // Far off, too sparse for a texture: long and tall suffices.
  const bool far_walls = span > c.corner_min_span_m && f.length_m > c.untextured_min_length_m &&
                         f.smooth_fraction <= c.untextured_max_fraction && f.rough_fraction <= c.untextured_max_fraction;
  if ((vertical_surface || corner_walls || far_walls) &&
      (f.length_m > c.building_min_extent_m || f.height_max_m > c.building_min_top_m)) {
    if (f.height_max_m < c.fence_max_top_m && f.width_m < c.fence_max_width_m && f.smooth_fraction < c.fence_max_smooth_fraction) {
      return kFence;
    }
    return kBuilding;
  }
  return kOtherObject;
}

}  // namespace saloam::labeller
