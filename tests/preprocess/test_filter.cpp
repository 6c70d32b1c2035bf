// Filter 1 (METHOD.md section 1): geometric gates, label rules for labels with and without
// motion, counters that account for every point, the same result with a helper thread,
// clustering against a brute-force reference, and the real labelled KITTI frame.

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "core/kitti/kitti_scan.hpp"
#include "core/parallel/helper_thread.hpp"
#include "core/preprocess/euclidean_clusters.hpp"
#include "core/preprocess/filter.hpp"
#include "tests/support/lidar_points.hpp"
#include "tests/support/test_data.hpp"

namespace saloam::preprocess {
namespace {

using semantic::make_label;
using test::point_at;

std::uint32_t dropped(const FilterCounters& c) {
  return c.non_finite + c.duplicate_return + c.too_close + c.too_far + c.outlier + c.unlabeled + c.unknown_label +
         c.moving + c.tiny_movable_cluster;
}

// Filter 1 with a helper thread (each scan's gates in two halves) keeps the same points in
// the same order, with the same counts, as on one thread.
void expect_same_with_helper(const Scan& scan, std::span<const std::uint32_t> labels, LabelKind kind) {
  parallel::HelperThread helper("test-filter2");
  Filter alone, halves(FilterConfig{}, &helper);
  std::vector<LabelledPoint> a, b;
  FilterCounters ca, cb;
  ASSERT_EQ(alone.run(scan, labels, kind, a, ca), halves.run(scan, labels, kind, b, cb));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].source_index, b[i].source_index) << i;
    ASSERT_EQ(a[i].x_m, b[i].x_m);
    ASSERT_EQ(a[i].y_m, b[i].y_m);
    ASSERT_EQ(a[i].z_m, b[i].z_m);
    ASSERT_EQ(a[i].sweep_fraction, b[i].sweep_fraction);
    ASSERT_EQ(a[i].label, b[i].label);
    ASSERT_EQ(a[i].ring, b[i].ring);
    ASSERT_EQ(a[i].group, b[i].group);
    ASSERT_EQ(a[i].movable_cluster, b[i].movable_cluster);
    ASSERT_EQ(a[i].flags, b[i].flags);
  }
  EXPECT_EQ(ca, cb);  // every count
}

TEST(Filter, GeometricGates) {
  Scan scan;
  scan.duration_ns = 100'000'000;
  scan.points = {point_at(10, 0, 0), point_at(3, 0, 0), point_at(200, 0, 0), point_at(std::numeric_limits<float>::quiet_NaN(), 0, 0),
                 point_at(0, std::numeric_limits<float>::infinity(), 0), point_at(0, -20, 1, 7)};
  scan.points[5].time_offset_ns = 25'000'000;
  scan.points.push_back(point_at(12, 0, 0));
  scan.points.back().flags = kPointDuplicateReturn;
  scan.points.push_back(point_at(14, 0, 0));
  scan.points.back().return_id = ReturnId::kLast;

  Filter filter;
  std::vector<LabelledPoint> kept;
  FilterCounters counters;
  ASSERT_EQ(filter.run(scan, {}, LabelKind::kNone, kept, counters), FilterResult::kOk);
  ASSERT_EQ(kept.size(), 2U);
  EXPECT_EQ(kept[0].source_index, 0U);
  EXPECT_EQ(kept[1].source_index, 5U);
  EXPECT_EQ(kept[1].ring, 7);
  EXPECT_FLOAT_EQ(kept[1].sweep_fraction, 0.25F);
  EXPECT_EQ(kept[1].group, semantic::LabelGroup::kInvalid);
  EXPECT_EQ(counters.too_close, 1U);
  EXPECT_EQ(counters.too_far, 1U);
  EXPECT_EQ(counters.non_finite, 2U);
  EXPECT_EQ(counters.duplicate_return, 2U);
  EXPECT_EQ(counters.input, counters.kept + dropped(counters));
  expect_same_with_helper(scan, {}, LabelKind::kNone);

  // A scan without per-point times: every point at the scan end.
  scan.duration_ns = 0;
  filter.run(scan, {}, LabelKind::kNone, kept, counters);
  EXPECT_EQ(kept[1].sweep_fraction, 1.0F);
}

TEST(Filter, LabelsWithMotion) {
  Scan scan;
  std::vector<std::uint32_t> labels;
  const auto add = [&](std::uint16_t id) {
    scan.points.push_back(point_at(10.0F + static_cast<float>(scan.points.size()), 0, 0));
    labels.push_back(make_label(id, 5));
  };
  const std::uint16_t ids[] = {semantic::kRoad, semantic::kOutlier, semantic::kUnlabeled, semantic::kMovingCar,
                                semantic::kCar,  semantic::kPerson,  semantic::kPole,      77, 4000};
  for (const std::uint16_t id : ids) add(id);
  Filter filter;
  std::vector<LabelledPoint> kept;
  FilterCounters counters;
  ASSERT_EQ(filter.run(scan, labels, LabelKind::kWithMotion, kept, counters), FilterResult::kOk);
  ASSERT_EQ(kept.size(), 4U);  // road, parked car, standing person, pole
  EXPECT_EQ(semantic::semantic_id(kept[1].label), semantic::kCar);
  EXPECT_EQ(kept[1].group, semantic::LabelGroup::kVehicle);
  EXPECT_EQ(kept[1].flags, 0);  // the labels say it is static: no mark
  EXPECT_EQ(semantic::instance_id(kept[1].label), 5);
  EXPECT_EQ(counters.outlier, 1U);
  EXPECT_EQ(counters.unlabeled, 1U);
  EXPECT_EQ(counters.moving, 1U);
  EXPECT_EQ(counters.unknown_label, 2U);
  EXPECT_EQ(counters.input, counters.kept + dropped(counters));
  expect_same_with_helper(scan, labels, LabelKind::kWithMotion);

  FilterConfig keep_unlabeled;
  keep_unlabeled.drop_unlabeled = false;
  Filter lenient(keep_unlabeled);
  lenient.run(scan, labels, LabelKind::kWithMotion, kept, counters);
  EXPECT_EQ(kept.size(), 5U);
  EXPECT_EQ(counters.unlabeled, 0U);
}

TEST(Filter, LabelCountMismatchIsRefused) {
  Scan scan;
  scan.points = {point_at(10, 0, 0), point_at(11, 0, 0)};
  const std::vector<std::uint32_t> labels{make_label(semantic::kRoad)};
  Filter filter;
  std::vector<LabelledPoint> kept{LabelledPoint{}};
  FilterCounters counters;
  EXPECT_EQ(filter.run(scan, labels, LabelKind::kWithMotion, kept, counters), FilterResult::kLabelMismatch);
  EXPECT_TRUE(kept.empty());
  // Without labels the count does not matter.
  EXPECT_EQ(filter.run(scan, labels, LabelKind::kNone, kept, counters), FilterResult::kOk);
}

TEST(Filter, LabelsWithoutMotionClusterMovablePoints) {
  // A car of 400 points (a 2 x 2 m patch at 5 cm), a tiny "car" blob of 5 points far away,
  // a building: the car is kept and marked, the blob dropped as noise.
  Scan scan;
  std::vector<std::uint32_t> labels;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) {
      scan.points.push_back(point_at(10.0F + 0.05F * i, 3.0F, 0.05F * j));
      labels.push_back(make_label(semantic::kCar));
    }
  }
  for (int i = 0; i < 5; ++i) {
    scan.points.push_back(point_at(-20.0F, 0.1F * i, 0.0F));
    labels.push_back(make_label(semantic::kCar));
  }
  for (int i = 0; i < 10; ++i) {
    scan.points.push_back(point_at(0.0F, -15.0F, 0.1F * i));
    labels.push_back(make_label(semantic::kBuilding));
  }
  Filter filter;
  std::vector<LabelledPoint> kept;
  FilterCounters counters;
  ASSERT_EQ(filter.run(scan, labels, LabelKind::kWithoutMotion, kept, counters), FilterResult::kOk);
  EXPECT_EQ(kept.size(), 410U);
  EXPECT_EQ(counters.tiny_movable_cluster, 5U);
  EXPECT_EQ(counters.movable_clusters, 1U);
  EXPECT_EQ(counters.movable_undecided, 400U);
  for (std::size_t i = 0; i < 400; ++i) {
    EXPECT_EQ(kept[i].movable_cluster, 1);
    EXPECT_EQ(kept[i].flags & kMovableUndecided, kMovableUndecided);
  }
  EXPECT_EQ(kept[400].movable_cluster, 0);
  EXPECT_EQ(kept[400].flags, 0);
  EXPECT_EQ(counters.input, counters.kept + dropped(counters));
  expect_same_with_helper(scan, labels, LabelKind::kWithoutMotion);
}

// Brute-force single linkage for the comparison.
std::vector<std::uint32_t> reference_clusters(const std::vector<LabelledPoint>& points, float tolerance) {
  const std::size_t n = points.size();
  std::vector<std::uint32_t> parent(n);
  for (std::size_t i = 0; i < n; ++i) parent[i] = static_cast<std::uint32_t>(i);
  const auto find = [&](std::uint32_t i) {
    while (parent[i] != i) i = parent[i];
    return i;
  };
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const float dx = points[i].x_m - points[j].x_m, dy = points[i].y_m - points[j].y_m, dz = points[i].z_m - points[j].z_m;
      if (dx * dx + dy * dy + dz * dz > tolerance * tolerance) continue;
      const auto a = find(static_cast<std::uint32_t>(i)), b = find(static_cast<std::uint32_t>(j));
      parent[std::max(a, b)] = std::min(a, b);
    }
  }
  // Number by first point, as EuclideanClusters does.
  std::vector<std::uint32_t> id(n, ~0u), cluster(n);
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto root = find(static_cast<std::uint32_t>(i));
    if (id[root] == ~0u) id[root] = next++;
    cluster[i] = id[root];
  }
  return cluster;
}

TEST(EuclideanClusters, MatchesBruteForceSingleLinkage) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    // Blobs of varied density, so that clusters touch, chain and stay apart.
    std::vector<LabelledPoint> points;
    std::uniform_real_distribution<float> centre(-6.0F, 6.0F), spread(0.05F, 0.6F);
    const int blobs = 3 + trial % 5;
    // From trial 10 the blobs gather around two places 700 km apart: the cells then span more
    // than one sort word holds, and the clustering sorts (key, point) pairs instead.
    const float far_m = trial < 10 ? 0.0F : 200000.0F;
    for (int b = 0; b < blobs; ++b) {
      const float side = b % 2 == 0 ? -far_m : far_m;
      const float cx = side + centre(rng), cy = side + centre(rng), cz = side + centre(rng) * 0.2F, r = spread(rng);
      std::uniform_real_distribution<float> offset(-r, r);
      const int count = 20 + static_cast<int>(rng() % 80);
      for (int k = 0; k < count; ++k) {
        LabelledPoint p;
        p.x_m = cx + offset(rng);
        p.y_m = cy + offset(rng);
        p.z_m = cz + offset(rng);
        points.push_back(p);
      }
    }
    EuclideanClusters clusters;
    clusters.run(points, 0.5F);
    EXPECT_EQ(clusters.cluster_of(), reference_clusters(points, 0.5F)) << "trial " << trial;
  }
}

TEST(Filter, RealLabelledKittiFrame) {
  SALOAM_REQUIRE_DATA(bin, "semantickitti_seq00/sequences/00/velodyne/000000.bin");
  SALOAM_REQUIRE_DATA(label, "semantickitti_seq00/sequences/00/labels/000000.label");
  const Scan scan = kitti::to_scan(kitti::read_velodyne_bin(bin));
  const auto labels = kitti::read_label_file(label, scan.points.size());
  Filter filter;
  std::vector<LabelledPoint> kept;
  FilterCounters with_motion, without_motion;
  ASSERT_EQ(filter.run(scan, labels, LabelKind::kWithMotion, kept, with_motion), FilterResult::kOk);
  EXPECT_EQ(with_motion.input, 124668U);
  EXPECT_EQ(with_motion.input, with_motion.kept + dropped(with_motion));
  EXPECT_GT(with_motion.moving, 0U);    // the moving motorcyclist
  EXPECT_GT(with_motion.outlier, 0U);
  EXPECT_GT(with_motion.too_close, 0U); // the ego vehicle's own returns
  EXPECT_GT(with_motion.kept, 100000U);
  for (const auto& p : kept) {
    const auto id = semantic::semantic_id(p.label);
    ASSERT_FALSE(semantic::is_moving(id));
    ASSERT_NE(id, semantic::kOutlier);
    ASSERT_NE(id, semantic::kUnlabeled);
    ASSERT_GE(p.x_m * p.x_m + p.y_m * p.y_m + p.z_m * p.z_m, 25.0F);
  }
  ASSERT_EQ(filter.run(scan, labels, LabelKind::kWithoutMotion, kept, without_motion), FilterResult::kOk);
  EXPECT_EQ(without_motion.input, without_motion.kept + dropped(without_motion));
  EXPECT_GE(without_motion.movable_clusters, 5U);  // 13 labelled car instances, some within 5 m or tiny
  EXPECT_GT(without_motion.movable_undecided, 1000U);
  expect_same_with_helper(scan, labels, LabelKind::kWithMotion);
  expect_same_with_helper(scan, labels, LabelKind::kWithoutMotion);
  expect_same_with_helper(scan, {}, LabelKind::kNone);
}

}  // namespace
}  // namespace saloam::preprocess
