// The range image of the second dynamic filter: seen through, seen again, occluded, out of
// view, labels, and queries of a motion-distorted scan.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/mapping/visibility_image.hpp"
#include "core/odometry/se3.hpp"
#include "core/semantic/semantic_class.hpp"
#include "tests/mapping/wall_scan.hpp"

namespace saloam::mapping {
namespace {

TEST(VisibilityImage, TellsSeenThroughFromSeenAgainAndOccluded) {
  std::vector<std::uint32_t> labels;
  const Scan scan = test::wall_scan(20.0, semantic::kBuilding, labels);
  VisibilityImage image;
  image.build(scan, labels, Eigen::Isometry3d::Identity(), false, VisibilityConfig{});
  ASSERT_FALSE(image.empty());
  EXPECT_TRUE(image.has_labels());
  EXPECT_EQ(image.rows(), test::kWallRings);

  VisibilitySample sample;
  // In front of the wall: the rays of the neighbourhood all went on to the wall.
  ASSERT_TRUE(image.lookup(Eigen::Vector3f(10.0F, 1.0F, -1.0F), sample));
  EXPECT_NEAR(sample.point_range_m, std::sqrt(102.0F), 1e-3F);
  EXPECT_GT(sample.neighbourhood_range_m, 19.0F);
  // On the wall: a return at the same range, with the wall's label.
  ASSERT_TRUE(image.lookup(Eigen::Vector3f(20.0F, 1.0F, -1.0F), sample));
  EXPECT_NEAR(sample.center_range_m, sample.point_range_m, 0.3F);
  EXPECT_EQ(sample.center_group, semantic::LabelGroup::kStructure);
  // Behind the wall: occluded.
  ASSERT_TRUE(image.lookup(Eigen::Vector3f(30.0F, 1.5F, -1.5F), sample));
  EXPECT_LT(sample.center_range_m, sample.point_range_m - 5.0F);
  // Above the highest ring, and behind the sensor where no ray returned.
  EXPECT_FALSE(image.lookup(Eigen::Vector3f(5.0F, 0.0F, 10.0F), sample));
  ASSERT_TRUE(image.lookup(Eigen::Vector3f(-20.0F, 0.0F, -1.0F), sample));
  EXPECT_TRUE(std::isinf(sample.center_range_m));
}

// A sensor moving 1 m forward and turning 2 degrees during the sweep: a point on the wall,
// given in the scan-end frame, still finds the return it lies on.
TEST(VisibilityImage, QueriesADistortedScanAtEachColumnsFiringTime) {
  Eigen::Isometry3d T_start_end = Eigen::Isometry3d::Identity();
  T_start_end.linear() = Eigen::AngleAxisd(2.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_start_end.translation() = Eigen::Vector3d(1.0, 0.0, 0.0);
  std::vector<std::uint32_t> labels;
  const Scan scan = test::wall_scan(15.0, semantic::kBuilding, labels, T_start_end, true);
  VisibilityImage timed;
  timed.build(scan, labels, T_start_end, true, VisibilityConfig{});
  VisibilityImage untimed;
  untimed.build(scan, labels, T_start_end, false, VisibilityConfig{});
  const Eigen::Isometry3d T_end_start = T_start_end.inverse();
  double worst_timed = 0.0;
  double worst_untimed = 0.0;
  for (double y = -12.0; y <= 12.0; y += 1.5) {
    const Eigen::Vector3f p_end = (T_end_start * Eigen::Vector3d(15.0, y, -0.8)).cast<float>();
    VisibilitySample a, b;
    ASSERT_TRUE(timed.lookup(p_end, a));
    ASSERT_TRUE(untimed.lookup(p_end, b));
    worst_timed = std::max(worst_timed, static_cast<double>(std::fabs(a.center_range_m - a.point_range_m)));
    worst_untimed = std::max(worst_untimed, static_cast<double>(std::fabs(b.center_range_m - b.point_range_m)));
  }
  EXPECT_LT(worst_timed, 0.25);
  EXPECT_GT(worst_untimed, 0.4);  // without the firing times the check would be off by the motion
}

TEST(VisibilityImage, EmptyScanAnswersNothing) {
  VisibilityImage image;
  image.build(Scan{}, {}, Eigen::Isometry3d::Identity(), false, VisibilityConfig{});
  VisibilitySample sample;
  EXPECT_TRUE(image.empty());
  EXPECT_FALSE(image.lookup(Eigen::Vector3f(10.0F, 0.0F, 0.0F), sample));
}

}  // namespace
}  // namespace saloam::mapping
