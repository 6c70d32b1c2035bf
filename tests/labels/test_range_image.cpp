// The range image on synthetic scans: its indexing by ring and clockwise azimuth, its build in
// halves on a helper, the fast atan2 its azimuths come from, and the cell counts over it.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

#include "core/parallel/helper_thread.hpp"
#include "core/range_image/cell_counts.hpp"
#include "core/range_image/fast_atan2.hpp"
#include "core/range_image/range_image.hpp"
#include "tests/labels/synthetic_scene.hpp"

namespace saloam {
namespace {

using range_image::RangeImage;
using range_image::RangeImageConfig;
using test::point_at;

// The range image's azimuths and filter 2's visibility image both bin by it.
TEST(FastAtan2, IsWithin1e5RadEverywhere) {
  double worst = 0.0;
  for (int i = 0; i < 3600; ++i) {
    const double a = -std::numbers::pi + 2.0 * std::numbers::pi * (i + 0.37) / 3600.0;
    for (const double r : {0.01, 1.0, 100.0}) {
      const auto y = static_cast<float>(r * std::sin(a));
      const auto x = static_cast<float>(r * std::cos(a));
      worst = std::max(worst, std::fabs(range_image::fast_atan2(y, x) - std::atan2(static_cast<double>(y), static_cast<double>(x))));
    }
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_EQ(range_image::fast_atan2(0.0F, 0.0F), 0.0F);
}

TEST(RangeImage, IndexesByRingAndClockwiseAzimuth) {
  Scan scan;
  scan.points.push_back(point_at(10.0F, 0.0F, 0.0F, 0));     // 0: azimuth 0, column 0
  scan.points.push_back(point_at(0.0F, -10.0F, 0.0F, 0));    // 1: right of the sensor: 90 deg clockwise
  scan.points.push_back(point_at(0.0F, 10.0F, 0.0F, 2));     // 2: left: 270 deg, ring 2
  scan.points.push_back(point_at(0.1F, 0.1F, 0.0F, 1));      // 3: closer than min_range: not placed
  scan.points.push_back(point_at(std::nanf(""), 1.0F, 0.0F, 1));  // 4: not finite
  scan.points.push_back(point_at(-10.0F, 0.001F, 0.0F, 0));  // 5: 180 deg
  scan.points.push_back(point_at(10.0F, -0.01F, 0.0F, 0));   // 6: just clockwise of 0: same cell as 0
  RangeImage image;
  image.build(scan, RangeImageConfig{360, 0.5F});
  EXPECT_EQ(image.rows(), 3);
  EXPECT_EQ(image.columns(), 360);
  EXPECT_EQ(image.point_count(), 7U);
  EXPECT_EQ(image.placed_count(), 5U);
  EXPECT_FALSE(image.placed(3));
  EXPECT_FALSE(image.placed(4));
  EXPECT_EQ(image.column(0), 0);
  EXPECT_EQ(image.column(1), 90);
  EXPECT_EQ(image.column(2), 270);
  EXPECT_EQ(image.row(2), 2);
  EXPECT_EQ(image.column(5), 180);  // y > 0: counter-clockwise of 180, so clockwise past it
  EXPECT_NEAR(image.range_xy(1), 10.0F, 1e-5F);
  // Cell (0, 0) holds points 0 and 6 in azimuth order; row 0 is a sequence in column order.
  ASSERT_EQ(image.cell(0, 0).size(), 2U);
  EXPECT_EQ(image.cell(0, 0)[0], 0U);
  EXPECT_EQ(image.cell(0, 0)[1], 6U);
  const auto row0 = image.row_points(0);
  ASSERT_EQ(row0.size(), 4U);
  EXPECT_EQ(row0[2], 1U);  // column 90
  EXPECT_EQ(row0[3], 5U);  // column 180
  for (std::uint32_t i : image.order()) EXPECT_EQ(image.order()[image.position(i)], i);
  EXPECT_TRUE(image.row_points(1).empty());
  EXPECT_EQ(image.cell(2, 270).size(), 1U);
}

// With a helper the image is built in halves (of the points, then of the rows): it must be
// the same image, with a permutation and without, on a scan with shared cells, points not
// placed and an odd number of rows.
TEST(RangeImage, HalvesOnAHelperGiveTheSameImage) {
  test::SyntheticScene scene;
  scene.boxes.push_back({{8.0F, 3.0F, -1.73F}, {12.0F, 5.0F, 1.0F}});
  Scan scan = test::render(scene);
  std::mt19937 random(7);
  for (std::size_t k = 0; k < scan.points.size(); k += 37) {
    LidarPoint p = scan.points[k];
    p.x_m += 0.001F;  // a second return in the same cell, just beside the first
    scan.points.push_back(p);
  }
  for (std::size_t k = 0; k < scan.points.size(); k += 101) scan.points[k].x_m = std::nanf("");
  for (std::size_t k = 50; k < scan.points.size(); k += 211) scan.points[k] = point_at(0.1F, 0.1F, 0.0F, 3);
  std::shuffle(scan.points.begin(), scan.points.end(), random);
  for (LidarPoint& p : scan.points) p.ring = static_cast<std::uint8_t>(std::min<int>(p.ring, 62));  // 63 rows
  std::vector<std::uint32_t> place(scan.points.size());
  std::iota(place.begin(), place.end(), 0U);
  std::shuffle(place.begin(), place.end(), random);

  parallel::HelperThread helper("test-image2");
  for (const bool permuted : {false, true}) {
    const std::span<const std::uint32_t> p = permuted ? std::span<const std::uint32_t>(place) : std::span<const std::uint32_t>{};
    RangeImage one, two;
    one.build(scan, RangeImageConfig{}, p);
    two.build(scan, RangeImageConfig{}, p, &helper);
    ASSERT_EQ(one.rows(), 63);
    ASSERT_EQ(two.rows(), one.rows());
    ASSERT_LT(one.placed_count(), one.point_count());
    ASSERT_TRUE(std::equal(one.order().begin(), one.order().end(), two.order().begin(), two.order().end()));
    std::size_t shared = 0;
    for (std::uint32_t i = 0; i < one.point_count(); ++i) {
      ASSERT_EQ(one.row(i), two.row(i)) << i;
      ASSERT_EQ(one.position(i), two.position(i)) << i;
      ASSERT_EQ(std::bit_cast<std::uint32_t>(one.azimuth(i)), std::bit_cast<std::uint32_t>(two.azimuth(i))) << i;
      ASSERT_EQ(std::bit_cast<std::uint32_t>(one.range(i)), std::bit_cast<std::uint32_t>(two.range(i))) << i;
      if (!one.placed(i)) continue;
      ASSERT_EQ(one.column(i), two.column(i)) << i;
      shared += one.cell(one.row(i), one.column(i)).size() > 1;
    }
    EXPECT_GT(shared, 1000U);
    for (int r = 0; r < one.rows(); ++r) ASSERT_EQ(one.row_begin(r), two.row_begin(r)) << r;
  }
}

// The count in a window of rows and wrapping columns is the count of its cells' returns.
TEST(CellCounts, WindowsCountTheirCellsReturnsAcrossColumnZero) {
  test::SyntheticScene scene;
  scene.boxes.push_back({{8.0F, -3.0F, -1.73F}, {12.0F, 5.0F, 1.0F}});  // across azimuth 0
  const Scan scan = test::render(scene);
  RangeImage image;
  image.build(scan, RangeImageConfig{512, 0.5F});
  std::mt19937 random(5);
  std::vector<std::uint8_t> flag(image.point_count());
  for (std::uint8_t& f : flag) f = random() % 3 == 0 ? 1 : 0;
  range_image::CellCounts counts;
  counts.build(image, [&](std::uint32_t i) { return flag[i] != 0; });
  std::uniform_int_distribution<int> row(0, image.rows() - 1), column(0, image.columns() - 1), half(0, 20);
  int nonzero = 0;
  for (int q = 0; q < 2000; ++q) {
    const int a = row(random), b = row(random), c = q < 200 ? q % 8 : column(random), h = half(random);
    const int r0 = std::min(a, b), r1 = std::max(a, b);
    int expected = 0;
    for (int r = r0; r <= r1; ++r) {
      for (int dc = -h; dc <= h; ++dc) {
        for (std::uint32_t i : image.cell(r, image.wrap_column(c + dc))) expected += flag[i];
      }
    }
    ASSERT_EQ(counts.window(r0, r1, c, h), expected) << "rows " << r0 << "-" << r1 << ", column " << c << " +- " << h;
    nonzero += expected > 0;
  }
  EXPECT_GT(nonzero, 500);
}

}  // namespace
}  // namespace saloam
