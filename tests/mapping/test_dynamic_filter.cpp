// The second dynamic filter's rules on a wall seen from a static sensor: map stability (seen
// through, seen again, another label), deletion, and the insertion gate with its pending
// clusters (confirmed, rejected, expired).

#include <gtest/gtest.h>

#include "core/mapping/dynamic_filter.hpp"
#include "core/semantic/semantic_class.hpp"
#include "tests/mapping/wall_scan.hpp"

namespace saloam::mapping {
namespace {

using map::FeatureKind;
using map::MapPoint;
using semantic::LabelGroup;

MapPoint map_point(float x, float y, float z, std::uint32_t label, bool movable) {
  MapPoint p;
  p.x_m = x;
  p.y_m = y;
  p.z_m = z;
  p.label = label;
  p.truth_label = label;
  p.group = semantic::label_group(semantic::semantic_id(label));
  p.flags = movable ? map::kMapPointMovable : 0;
  return p;
}

VisibilityImage wall_image(std::uint32_t label) {
  std::vector<std::uint32_t> labels;
  const Scan scan = test::wall_scan(20.0, label, labels);
  VisibilityImage image;
  image.build(scan, labels, Eigen::Isometry3d::Identity(), false, VisibilityConfig{});
  return image;
}

std::vector<MapPoint> all_points(const map::CubeMap& map) {
  std::vector<std::uint32_t> slots;
  map.allocated_slots(slots);
  std::vector<MapPoint> points;
  for (const auto slot : slots) {
    for (const auto& p : map.cloud(slot, FeatureKind::kPlane)) points.push_back(p);
  }
  return points;
}

TEST(DynamicFilter, GhostInFrontOfTheWallIsSeenThroughAndDeleted) {
  const DynamicFilter filter;
  map::CubeMap map;
  const std::vector<MapPoint> points = {map_point(10.0F, 0.5F, -1.0F, semantic::kCar, true),        // ghost
                                        map_point(20.0F, 0.5F, -1.0F, semantic::kBuilding, false)};  // the wall
  map.insert(FeatureKind::kPlane, points, 0.0F, 3.0F);
  std::vector<std::uint32_t> slots;
  map.local_slots(Eigen::Vector3d::Zero(), slots);
  const VisibilityImage image = wall_image(semantic::kBuilding);
  DynamicFilterCounters counters;
  filter.update_map(map, slots, Eigen::Isometry3d::Identity(), image, counters);
  EXPECT_EQ(counters.checked, 2U);
  EXPECT_EQ(counters.seen_through, 1U);
  EXPECT_EQ(counters.seen_again, 1U);
  // -0.5 per scan from 0: below -1 on the third scan.
  filter.update_map(map, slots, Eigen::Isometry3d::Identity(), image, counters);
  ASSERT_EQ(all_points(map).size(), 2U);
  filter.update_map(map, slots, Eigen::Isometry3d::Identity(), image, counters);
  const auto left = all_points(map);
  ASSERT_EQ(left.size(), 1U);
  EXPECT_EQ(left[0].label, semantic::kBuilding);
  EXPECT_FLOAT_EQ(left[0].stability, 3.0F * 0.4F);
  EXPECT_EQ(counters.deleted, 1U);
}

TEST(DynamicFilter, AnotherLabelPenalisesMovablePointsOnly) {
  const DynamicFilter filter;
  map::CubeMap map;
  // Both on the wall, which this scan labels "building": the car point conflicts (SuMa++: -1).
  const std::vector<MapPoint> points = {map_point(20.0F, 0.5F, -1.0F, semantic::kCar, true),
                                        map_point(20.0F, -3.0F, -1.0F, semantic::kFence, false)};
  map.insert(FeatureKind::kPlane, points, 0.0F, 3.0F);
  std::vector<std::uint32_t> slots;
  map.local_slots(Eigen::Vector3d::Zero(), slots);
  DynamicFilterCounters counters;
  filter.update_map(map, slots, Eigen::Isometry3d::Identity(), wall_image(semantic::kBuilding), counters);
  EXPECT_EQ(counters.label_conflicts, 1U);  // the car
  EXPECT_EQ(counters.seen_again, 1U);       // fence and building are one group (structure)
  const auto after = all_points(map);
  for (const auto& p : after) {
    if (p.group == LabelGroup::kVehicle) {
      EXPECT_FLOAT_EQ(p.stability, -1.0F);
    } else {
      EXPECT_FLOAT_EQ(p.stability, 0.4F);
    }
  }
}

TEST(DynamicFilter, FarPointsAreNotScored) {
  DynamicFilterConfig config;
  config.max_check_range_m = 15.0F;
  const DynamicFilter filter(config);
  map::CubeMap map;
  const std::vector<MapPoint> points = {map_point(20.0F, 0.5F, -1.0F, semantic::kBuilding, false)};
  map.insert(FeatureKind::kPlane, points, 0.0F, 3.0F);
  std::vector<std::uint32_t> slots;
  map.local_slots(Eigen::Vector3d::Zero(), slots);
  DynamicFilterCounters counters;
  filter.update_map(map, slots, Eigen::Isometry3d::Identity(), wall_image(semantic::kBuilding), counters);
  EXPECT_EQ(counters.checked, 0U);
}

MapCandidate candidate(float x, float y, std::uint32_t label, bool supported, std::uint64_t cluster) {
  MapCandidate c;
  c.point = map_point(x, y, -1.0F, label, semantic::is_movable(semantic::semantic_id(label)));
  c.kind = FeatureKind::kPlane;
  c.supported = supported;
  c.cluster = cluster;
  return c;
}

using Insert = std::array<std::vector<MapPoint>, map::kFeatureKinds>;

TEST(DynamicFilter, GateInsertsStaticAndSupportedAndHoldsTheRest) {
  DynamicFilter filter;
  const std::vector<MapCandidate> candidates = {
      candidate(20.0F, 0.0F, semantic::kBuilding, false, 0),  // static: always in
      candidate(20.0F, 1.0F, semantic::kCar, true, 7),        // cluster 7: 2 of 3 supported
      candidate(20.0F, 1.2F, semantic::kCar, true, 7),
      candidate(20.0F, 1.4F, semantic::kCar, false, 7),
      candidate(20.0F, -4.0F, semantic::kCar, false, 9),       // cluster 9: no support
      candidate(20.0F, -4.2F, semantic::kCar, true, 9),
      candidate(20.0F, -4.4F, semantic::kCar, false, 9),
  };
  Insert insert;
  DynamicFilterCounters counters;
  filter.gate(candidates, insert, counters);
  EXPECT_EQ(insert[1].size(), 4U);
  EXPECT_EQ(counters.movable_features, 6U);
  EXPECT_EQ(counters.movable_inserted, 3U);
  EXPECT_EQ(counters.movable_held, 3U);
  EXPECT_EQ(filter.pending_points(), 3U);
}

TEST(DynamicFilter, PendingClustersAreDecidedByLaterScans) {
  const VisibilityImage car_wall = wall_image(semantic::kCar);
  const VisibilityImage building_wall = wall_image(semantic::kBuilding);
  const VisibilityImage nothing;
  Insert insert;
  DynamicFilterCounters counters;

  // Seen again with its label: a parked car, inserted.
  DynamicFilter parked;
  parked.gate(std::vector<MapCandidate>{candidate(20.0F, 1.0F, semantic::kCar, false, 1)}, insert, counters);
  parked.decide_pending(Eigen::Isometry3d::Identity(), car_wall, insert, counters);
  EXPECT_EQ(counters.pending_confirmed, 1U);
  EXPECT_EQ(insert[1].size(), 1U);
  EXPECT_EQ(parked.pending_points(), 0U);

  // Seen through (the car was 10 m in front of the wall and has gone): dropped.
  DynamicFilter moved;
  moved.gate(std::vector<MapCandidate>{candidate(10.0F, 1.0F, semantic::kCar, false, 2)}, insert, counters);
  moved.decide_pending(Eigen::Isometry3d::Identity(), building_wall, insert, counters);
  EXPECT_EQ(counters.pending_rejected, 1U);
  EXPECT_EQ(moved.pending_points(), 0U);

  // Another label at its range: dropped too.
  DynamicFilter relabelled;
  relabelled.gate(std::vector<MapCandidate>{candidate(20.0F, 1.0F, semantic::kCar, false, 3)}, insert, counters);
  relabelled.decide_pending(Eigen::Isometry3d::Identity(), building_wall, insert, counters);
  EXPECT_EQ(counters.pending_rejected, 2U);

  // No evidence: kept for pending_max_scans scans, then dropped.
  DynamicFilter unseen;
  unseen.gate(std::vector<MapCandidate>{candidate(20.0F, 1.0F, semantic::kCar, false, 4)}, insert, counters);
  for (std::uint32_t scan = 0; scan < DynamicFilterConfig{}.pending_max_scans; ++scan) {
    unseen.decide_pending(Eigen::Isometry3d::Identity(), nothing, insert, counters);
    EXPECT_EQ(unseen.pending_points(), 1U);
  }
  unseen.decide_pending(Eigen::Isometry3d::Identity(), nothing, insert, counters);
  EXPECT_EQ(unseen.pending_points(), 0U);
  EXPECT_EQ(counters.pending_expired, 1U);
}

TEST(DynamicFilter, ClusterKeysSeparateScansAndObjects) {
  const auto car = semantic::make_label(semantic::kCar, 12);
  EXPECT_NE(cluster_key(1, car, 0, 5), cluster_key(2, car, 0, 5));
  EXPECT_EQ(cluster_key(1, car, 0, 5), cluster_key(1, car, 3, 9));     // instance id wins
  EXPECT_EQ(cluster_key(1, semantic::kCar, 3, 5), cluster_key(1, semantic::kCar, 3, 9));  // cluster number
  EXPECT_NE(cluster_key(1, semantic::kCar, 0, 5), cluster_key(1, semantic::kCar, 0, 9));  // alone
  EXPECT_LT(cluster_key(1, car, 0, 0), cluster_key(2, semantic::kCar, 0, 0));             // later scans sort after
}

}  // namespace
}  // namespace saloam::mapping
