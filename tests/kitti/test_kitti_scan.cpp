// KITTI scan and label files: the real SemanticKITTI frames, and malformed input.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include "core/kitti/kitti_scan.hpp"
#include "core/semantic/semantic_class.hpp"
#include "tests/support/test_data.hpp"

namespace saloam::kitti {
namespace {

const char* const kScan0 = "semantickitti_seq00/sequences/00/velodyne/000000.bin";
const char* const kLabel0 = "semantickitti_seq00/sequences/00/labels/000000.label";

TEST(KittiScan, RealScanHas64LinesOrderedTopDown) {
  SALOAM_REQUIRE_DATA(bin, kScan0);
  const auto points = read_velodyne_bin(bin);
  ASSERT_EQ(points.size(), 124668U);  // data README
  const ScanLines lines = split_scan_lines(points);
  EXPECT_EQ(lines.line_count, 64U);

  // Mean elevation per line falls from the top line to the bottom one (KITTI's laser order).
  std::vector<double> sum(lines.line_count, 0.0);
  std::vector<int> count(lines.line_count, 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    sum[lines.order_index[i]] += std::atan2(p.z_m, std::hypot(p.x_m, p.y_m));
    ++count[lines.order_index[i]];
  }
  int inversions = 0;
  for (std::size_t l = 1; l < lines.line_count; ++l) {
    if (sum[l] / count[l] > sum[l - 1] / count[l - 1]) ++inversions;
  }
  // Near-horizontal close-range lines can swap their means; the order holds overall.
  EXPECT_LE(inversions, 2);
  EXPECT_GT(sum.front() / count.front(), 0.02);   // about +2 deg
  EXPECT_LT(sum.back() / count.back(), -0.38);    // about -24 deg
}

TEST(KittiScan, ToScanRingsAndAzimuth) {
  SALOAM_REQUIRE_DATA(bin, kScan0);
  const auto points = read_velodyne_bin(bin);
  const Scan scan = to_scan(points, 7);
  EXPECT_EQ(scan.sequence, 7U);
  ASSERT_EQ(scan.points.size(), points.size());
  EXPECT_EQ(scan.points.front().ring, 63);
  EXPECT_EQ(scan.points.back().ring, 0);
  for (const auto& p : scan.points) {
    ASSERT_LT(p.azimuth_cdeg, 36000);
    ASSERT_EQ(p.time_offset_ns, 0U);
  }
  // A point on the left (y > 0, x = 0) is at 270 deg clockwise.
  const Scan left = to_scan({{0.0F, 10.0F, 0.0F, 0.5F}});
  EXPECT_EQ(left.points[0].azimuth_cdeg, 27000);
  EXPECT_FLOAT_EQ(left.points[0].range_m, 10.0F);
  EXPECT_FLOAT_EQ(left.points[0].intensity, 127.5F);
}

TEST(KittiLabels, RealLabelsAreKnownIds) {
  SALOAM_REQUIRE_DATA(bin, kScan0);
  SALOAM_REQUIRE_DATA(label, kLabel0);
  const auto points = read_velodyne_bin(bin);
  const auto labels = read_label_file(label, points.size());
  std::map<std::uint16_t, int> histogram;
  for (auto word : labels) ++histogram[semantic::semantic_id(word)];
  for (const auto& [id, n] : histogram) EXPECT_TRUE(semantic::is_known(id)) << id;
  EXPECT_GT(histogram[semantic::kRoad], 10000);
  EXPECT_GT(histogram[semantic::kMovingMotorcyclist], 0);  // data README: one moving motorcyclist
}

TEST(KittiLabels, CountMismatchNamesTheFile) {
  SALOAM_REQUIRE_DATA(label, kLabel0);
  try {
    (void)read_label_file(label, 5);
    FAIL() << "expected KittiFileError";
  } catch (const KittiFileError& e) {
    EXPECT_NE(std::string(e.what()).find("000000.label"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("124668"), std::string::npos) << e.what();
  }
}

TEST(KittiFiles, MalformedFilesAreRefused) {
  const auto dir = std::filesystem::temp_directory_path() / "saloam_test_kitti";
  std::filesystem::create_directories(dir);
  const auto odd = dir / "odd.bin";
  std::ofstream(odd, std::ios::binary) << "0123456789";  // 10 bytes: not a whole record
  EXPECT_THROW((void)read_velodyne_bin(odd), KittiFileError);
  EXPECT_THROW((void)read_velodyne_bin(dir / "missing.bin"), KittiFileError);

  const std::vector<KittiPoint> bad{{1.0F, std::nanf(""), 0.0F, 0.0F}};
  write_velodyne_bin(dir / "nan.bin", bad);
  EXPECT_THROW((void)read_velodyne_bin(dir / "nan.bin"), KittiFileError);

  const std::vector<std::uint32_t> words{semantic::make_label(semantic::kCar, 3)};
  write_label_file(dir / "one.label", words);
  EXPECT_EQ(read_label_file(dir / "one.label", 1), words);
  std::filesystem::remove_all(dir);
}

// A full disk shows only when the stream is flushed: a write that is not checked after close
// loses the file silently. /dev/full fails every write with ENOSPC.
TEST(KittiFiles, FullDiskAndDirectoriesAreErrors) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const std::vector<KittiPoint> one{{1.0F, 2.0F, 3.0F, 0.5F}};
  EXPECT_THROW(write_velodyne_bin("/dev/full", one), KittiFileError);
  EXPECT_THROW(write_label_file("/dev/full", {7u}), KittiFileError);
  const auto dir = std::filesystem::temp_directory_path() / "saloam_test_kitti_dir";
  std::filesystem::create_directories(dir);
  try {
    (void)read_velodyne_bin(dir);
    ADD_FAILURE() << "read a directory as a scan";
  } catch (const KittiFileError& e) {
    EXPECT_NE(std::string(e.what()).find("saloam_test_kitti_dir"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(SemanticClass, GroupsAndMotion) {
  using namespace semantic;
  EXPECT_EQ(semantic_id(make_label(kPole, 9)), kPole);
  EXPECT_EQ(instance_id(make_label(kPole, 9)), 9);
  EXPECT_TRUE(is_moving(kMovingTruck));
  EXPECT_EQ(static_class(kMovingTruck), kTruck);
  EXPECT_EQ(moving_class(kPerson), std::optional<std::uint16_t>(kMovingPerson));
  EXPECT_EQ(moving_class(kBicycle), std::nullopt);
  EXPECT_TRUE(is_movable(kMovingCar));
  EXPECT_FALSE(is_movable(kBuilding));
  EXPECT_EQ(label_group(kLaneMarking), LabelGroup::kGround);
  EXPECT_EQ(label_group(kTrunk), LabelGroup::kPoleLike);
  EXPECT_EQ(label_group(kMovingCar), LabelGroup::kInvalid);
  EXPECT_EQ(label_group(kOutlier), LabelGroup::kInvalid);
  EXPECT_EQ(label_group(kTruck), LabelGroup::kVehicle);
  EXPECT_EQ(label_group(123), LabelGroup::kInvalid);
  EXPECT_EQ(class_name(kMovingOtherVehicle), "moving-other-vehicle");
}

}  // namespace
}  // namespace saloam::kitti
