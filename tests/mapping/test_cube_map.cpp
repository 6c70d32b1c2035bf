// The rolling cube map: A-LOAM's cube indexing, voxel merging per label group, the window's
// roll and the freeing of cubes, and bounded memory on a drive that leaves the grid.

#include <gtest/gtest.h>

#include <random>

#include "core/map/cube_map.hpp"

namespace saloam::map {
namespace {

MapPoint point(float x, float y, float z, semantic::LabelGroup group = semantic::LabelGroup::kStructure,
               std::uint32_t label = 50) {
  MapPoint p;
  p.x_m = x;
  p.y_m = y;
  p.z_m = z;
  p.group = group;
  p.label = label;
  p.truth_label = label;
  return p;
}

std::size_t total_points(const CubeMap& map) {
  return map.point_count(FeatureKind::kEdge) + map.point_count(FeatureKind::kPlane);
}

TEST(CubeMap, CubeOfIsALoamsIndexing) {
  const CubeMap map;
  // A-LOAM: int((x + 25) / 50), minus one when x + 25 < 0.
  EXPECT_EQ(map.cube_of({24.9, 0.0, 0.0}).x(), 0);
  EXPECT_EQ(map.cube_of({25.0, 0.0, 0.0}).x(), 1);
  EXPECT_EQ(map.cube_of({-25.0, 0.0, 0.0}).x(), 0);
  EXPECT_EQ(map.cube_of({-25.1, 0.0, 0.0}).x(), -1);
  EXPECT_EQ(map.cube_of({0.0, -80.0, 130.0}), CubeCoord(0, -2, 3));
  EXPECT_EQ(map.window_origin(), CubeCoord(-10, -10, -5));  // A-LOAM's centre 10, 10, 5
}

TEST(CubeMap, PointsInOneVoxelMergeIntoTheirCentroid) {
  CubeMap map;
  const std::vector<MapPoint> first = {point(0.1F, 0.1F, 0.1F), point(0.3F, 0.3F, 0.3F)};
  auto counts = map.insert(FeatureKind::kPlane, first, 0.25F, 3.0F);
  EXPECT_EQ(counts.created, 1U);
  EXPECT_EQ(counts.touched_cubes, 1U);
  ASSERT_EQ(map.point_count(FeatureKind::kPlane), 1U);
  std::vector<std::uint32_t> slots;
  map.allocated_slots(slots);
  ASSERT_EQ(slots.size(), 1U);
  MapPoint merged = map.cloud(slots[0], FeatureKind::kPlane)[0];
  EXPECT_FLOAT_EQ(merged.x_m, 0.2F);
  EXPECT_EQ(merged.observations, 1U);

  // A re-observation: the old centroid counts as one point (A-LOAM), stability rises.
  const std::vector<MapPoint> second = {point(0.6F, 0.6F, 0.6F)};
  counts = map.insert(FeatureKind::kPlane, second, 0.25F, 3.0F);
  EXPECT_EQ(counts.merged, 1U);
  EXPECT_EQ(counts.created, 0U);
  merged = map.cloud(slots[0], FeatureKind::kPlane)[0];
  EXPECT_FLOAT_EQ(merged.x_m, 0.4F);
  EXPECT_FLOAT_EQ(merged.stability, 0.25F);
  EXPECT_EQ(merged.observations, 2U);
  EXPECT_TRUE(map.invariants_hold());
}

TEST(CubeMap, GroupsAndKindsNeverMerge) {
  CubeMap map;
  const std::vector<MapPoint> points = {point(0.1F, 0.1F, 0.1F, semantic::LabelGroup::kStructure),
                                        point(0.2F, 0.2F, 0.2F, semantic::LabelGroup::kGround, 40),
                                        point(0.3F, 0.3F, 0.3F, semantic::LabelGroup::kVehicle, 10)};
  map.insert(FeatureKind::kPlane, points, 0.0F, 3.0F);
  map.insert(FeatureKind::kEdge, points, 0.0F, 3.0F);
  EXPECT_EQ(map.point_count(FeatureKind::kPlane), 3U);
  EXPECT_EQ(map.point_count(FeatureKind::kEdge), 3U);
  EXPECT_TRUE(map.invariants_hold());
}

TEST(CubeMap, MergeWeightCapMakesALongTermAverage) {
  CubeMapConfig config;
  config.merge_weight_cap = 100;
  CubeMap map(config);
  for (int i = 0; i < 9; ++i) {
    const std::vector<MapPoint> p = {point(0.1F, 0.1F, 0.1F)};
    map.insert(FeatureKind::kPlane, p, 0.0F, 3.0F);
  }
  const std::vector<MapPoint> outlier = {point(0.7F, 0.1F, 0.1F)};
  map.insert(FeatureKind::kPlane, outlier, 0.0F, 3.0F);
  std::vector<std::uint32_t> slots;
  map.allocated_slots(slots);
  EXPECT_NEAR(map.cloud(slots[0], FeatureKind::kPlane)[0].x_m, 0.16F, 1e-5F);  // (9 * 0.1 + 0.7) / 10
}

TEST(CubeMap, PointsOutsideTheWindowAreDropped) {
  CubeMap map;
  const std::vector<MapPoint> far = {point(600.0F, 0.0F, 0.0F), point(0.0F, 0.0F, 300.0F)};
  const auto counts = map.insert(FeatureKind::kEdge, far, 0.0F, 3.0F);
  EXPECT_EQ(counts.outside_window, 2U);
  EXPECT_EQ(map.allocated_cubes(), 0U);
}

TEST(CubeMap, WindowRollsNearABorderAndFreesCubesThatFallOut) {
  CubeMapConfig config;
  config.retain_half_width = 10;  // A-LOAM: the whole window
  CubeMap map(config);
  const std::vector<MapPoint> at_origin = {point(1.0F, 1.0F, 1.0F)};
  map.insert(FeatureKind::kPlane, at_origin, 0.0F, 3.0F);
  // Sensor in cube 5: 15 cubes from the low border, 5 from the high one: no roll.
  EXPECT_EQ(map.recentre({250.0, 0.0, 0.0}), 0U);
  EXPECT_EQ(map.window_origin().x(), -10);
  // Cube 10 is 20 from the low border, within 3 of the high one: the window moves by 3.
  map.recentre({500.0, 0.0, 0.0});
  EXPECT_EQ(map.window_origin().x(), -7);
  EXPECT_EQ(map.allocated_cubes(), 1U);
  // Cube 20: the window moves to [3, 24) and the cube at the origin falls out.
  EXPECT_EQ(map.recentre({1000.0, 0.0, 0.0}), 1U);
  EXPECT_EQ(map.window_origin().x(), 3);
  EXPECT_EQ(map.allocated_cubes(), 0U);
  EXPECT_EQ(total_points(map), 0U);
  // The other direction and the other axes.
  map.recentre({1000.0, -700.0, -300.0});
  EXPECT_TRUE(map.in_window(map.cube_of({1000.0, -700.0, -300.0})));
  EXPECT_TRUE(map.invariants_hold());
}

TEST(CubeMap, CubesBeyondTheRetentionRadiusAreFreed) {
  CubeMap map;  // retain_half_width 4
  const std::vector<MapPoint> points = {point(1.0F, 1.0F, 1.0F), point(201.0F, 1.0F, 1.0F), point(1.0F, -199.0F, 1.0F)};
  map.insert(FeatureKind::kPlane, points, 0.0F, 3.0F);
  EXPECT_EQ(map.recentre({0.0, 0.0, 0.0}), 0U);   // cubes 0, 4 and -4 along x / y: all within 4
  EXPECT_EQ(map.allocated_cubes(), 3U);
  EXPECT_EQ(map.recentre({50.0, 0.0, 0.0}), 0U);   // sensor in cube 1: (0, -4) is 4 away, (4, 0) 3
  EXPECT_EQ(map.allocated_cubes(), 3U);
  EXPECT_EQ(map.recentre({260.0, 0.0, 0.0}), 2U);  // cube 5: (0, 0) and (0, -4) are 5 away
  EXPECT_EQ(map.allocated_cubes(), 1U);
  EXPECT_TRUE(map.invariants_hold());
}

TEST(CubeMap, LocalMapIsTheCubesAroundTheSensor) {
  CubeMap map;  // the points cover +-4 cubes: all retained
  std::vector<MapPoint> points;
  for (int i = -4; i <= 4; ++i) {
    for (int j = -4; j <= 4; ++j) {
      for (int k = -2; k <= 2; ++k) points.push_back(point(50.0F * i, 50.0F * j, 50.0F * k));
    }
  }
  map.insert(FeatureKind::kPlane, points, 0.0F, 3.0F);
  EXPECT_EQ(map.allocated_cubes(), 9U * 9U * 5U);
  std::vector<std::uint32_t> local;
  map.local_slots({0.0, 0.0, 0.0}, local);
  EXPECT_EQ(local.size(), 5U * 5U * 3U);  // +-2, +-2, +-1 (A-LOAM)
  for (const std::uint32_t slot : local) {
    const CubeCoord c = map.slot_coord(slot);
    EXPECT_LE(std::abs(c.x()), 2);
    EXPECT_LE(std::abs(c.y()), 2);
    EXPECT_LE(std::abs(c.z()), 1);
  }
}

TEST(CubeMap, UpdateAndEraseKeepsOrder) {
  CubeMap map;
  std::vector<MapPoint> points;
  for (int i = 0; i < 20; ++i) points.push_back(point(1.0F * i, 0.0F, 0.0F));
  map.insert(FeatureKind::kPlane, points, 0.0F, 3.0F);
  std::vector<std::uint32_t> slots;
  map.allocated_slots(slots);
  const auto removed = map.update_and_erase(slots[0], FeatureKind::kPlane, [](MapPoint& p) {
    p.stability -= 1.0F;
    return p.x_m > 9.5F;
  });
  EXPECT_EQ(removed, 10U);
  EXPECT_EQ(map.point_count(FeatureKind::kPlane), 10U);
  EXPECT_FLOAT_EQ(map.cloud(slots[0], FeatureKind::kPlane)[0].stability, -1.0F);
  EXPECT_TRUE(map.invariants_hold());
}

// A 30 km drive that leaves the grid many times over: the cube count never exceeds the window,
// and the point count levels off instead of growing with the distance.
TEST(CubeMap, MemoryStaysBoundedWhenThePathLeavesTheGrid) {
  CubeMap map;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> around(-40.0F, 40.0F);
  std::vector<MapPoint> scan;
  std::size_t points_at_5km = 0;
  std::size_t max_cubes = 0;
  for (int step = 0; step <= 3000; ++step) {
    // A square-ish spiral: east, then north, so that two axes roll.
    const double s = 10.0 * step;
    const Eigen::Vector3d sensor(step < 1500 ? s : 15000.0, step < 1500 ? 0.0 : s - 15000.0, 2.0);
    map.recentre(sensor);
    scan.clear();
    for (int i = 0; i < 500; ++i) {
      scan.push_back(point(static_cast<float>(sensor.x()) + around(rng), static_cast<float>(sensor.y()) + around(rng),
                           0.1F * around(rng)));
    }
    map.insert(FeatureKind::kPlane, scan, 0.0F, 3.0F);
    max_cubes = std::max(max_cubes, map.allocated_cubes());
    if (step == 500) points_at_5km = total_points(map);
  }
  EXPECT_LE(max_cubes, map.capacity_cubes());
  EXPECT_LE(max_cubes, 21U * 21U * 11U);
  EXPECT_GT(points_at_5km, 0U);
  EXPECT_LE(total_points(map), points_at_5km * 11 / 10);  // no growth with distance
  EXPECT_TRUE(map.invariants_hold());
}

TEST(CubeMap, RefusesABadConfig) {
  CubeMapConfig small;
  small.retain_half_width = 1;
  EXPECT_THROW(CubeMap{small}, std::invalid_argument);
  CubeMapConfig config;
  config.recentre_margin = 6;
  config.depth = 11;
  EXPECT_THROW(CubeMap{config}, std::invalid_argument);
  config = CubeMapConfig{};
  config.plane_voxel_m = 0.0F;
  EXPECT_THROW(CubeMap{config}, std::invalid_argument);
}

}  // namespace
}  // namespace saloam::map
