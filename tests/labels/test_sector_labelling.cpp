// The rule-based labeller in parts of a scan (core/labeller/sector_labelling): the parts
// labelled while the scan arrives give the labels of the same parts labelled at its end.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "core/labeller/label_source_factory.hpp"
#include "core/labeller/sector_labelling.hpp"
#include "tests/labels/synthetic_scene.hpp"

namespace saloam {
namespace {

using labeller::SectorConfig;
using labeller::SectorLabelling;

// A street in the decoder's order: firing by firing from behind the vehicle (the default cut,
// 180 deg), each firing's returns ring by ring.
Scan street_in_firing_order() {
  test::SyntheticScene scene;
  scene.noise_m = 0.005F;
  const float g = scene.ground_z_m;
  scene.boxes.push_back({{6.0F, -4.0F, g + 0.25F}, {10.5F, -2.2F, g + 1.5F}});    // a car ahead, right
  scene.boxes.push_back({{7.5F, 4.0F, g + 0.25F}, {10.5F, 5.8F, g + 1.5F}});      // one across the first part's end
  scene.boxes.push_back({{-9.0F, 2.5F, g + 0.25F}, {-4.5F, 4.3F, g + 1.5F}});     // one behind, left
  scene.boxes.push_back({{12.0F, 6.0F, g}, {12.15F, 6.15F, g + 5.0F}});           // a pole
  scene.boxes.push_back({{-20.0F, -15.0F, g}, {20.0F, -14.5F, g + 8.0F}});        // a wall along the right
  scene.boxes.push_back({{-40.0F, 4.0F, g}, {40.0F, 8.0F, g + 0.12F}});           // a sidewalk, left
  Scan scan = test::render(scene);
  const auto turned = [](const LidarPoint& p) { return (p.azimuth_cdeg + 36000 - 18000) % 36000; };
  std::stable_sort(scan.points.begin(), scan.points.end(),
                   [&](const LidarPoint& a, const LidarPoint& b) { return turned(a) < turned(b); });
  scan.sequence = 41;
  return scan;
}

SectorConfig three_parts() { return SectorConfig{{150.0F, 310.0F}, 20.0F}; }

std::vector<semantic::LabelWord> labels_of_whole(const Scan& scan) {
  labeller::RuleBasedLabeller whole;
  std::vector<semantic::LabelWord> labels;
  whole.label(scan, labels);
  return labels;
}

std::vector<semantic::LabelWord> labels_in_parts(const Scan& scan, const SectorConfig& sectors) {
  SectorLabelling parts({}, sectors);
  std::vector<semantic::LabelWord> labels;
  parts.label(scan, labels);
  return labels;
}

TEST(SectorLabelling, PartsLabelledAsTheScanArrivesAreThoseLabelledAtItsEnd) {
  const Scan scan = street_in_firing_order();
  SectorLabelling at_end({}, three_parts());
  std::vector<semantic::LabelWord> expected;
  at_end.label(scan, expected);
  EXPECT_EQ(at_end.parts_at_finish(), 3U);

  SectorLabelling arriving({}, three_parts());
  arriving.start();
  // The first part is labelled once a firing 170 deg past the first has arrived, not before.
  const auto past = std::find_if(scan.points.begin(), scan.points.end(), [&](const LidarPoint& p) {
    return azimuth_from_start_cdeg(scan, static_cast<std::size_t>(&p - scan.points.data())) >= 17000;
  });
  ASSERT_NE(past, scan.points.end());
  const auto first_past = static_cast<std::size_t>(past - scan.points.begin());
  EXPECT_EQ(arriving.label_arrived(scan, first_past), 0U);
  EXPECT_EQ(arriving.label_arrived(scan, first_past + 1), 1U);
  std::size_t done = 0;
  for (std::size_t arrived = 0; arrived < scan.points.size(); arrived += 3001) {
    done = arriving.label_arrived(scan, arrived);
  }
  EXPECT_EQ(done, 2U);  // the last part waits for the scan's end
  std::vector<semantic::LabelWord> labels;
  arriving.finish(scan, labels);
  EXPECT_EQ(arriving.parts_at_finish(), 1U);
  EXPECT_EQ(labels, expected);
}

TEST(SectorLabelling, OnePartIsTheWholeScansLabeller) {
  const Scan scan = street_in_firing_order();
  EXPECT_TRUE(SectorLabelling({}, SectorConfig{{}, 20.0F}).ready_at_cdeg().empty());
  EXPECT_EQ(labels_in_parts(scan, SectorConfig{{}, 20.0F}), labels_of_whole(scan));
}

// The margins keep what a point's neighbourhood says: the parts name almost every point as the
// whole scan does (here a car, a pole, a wall and a sidewalk that cross parts' edges).
TEST(SectorLabelling, PartsNameThePointsAsTheWholeScanDoes) {
  const Scan scan = street_in_firing_order();
  const std::vector<semantic::LabelWord> expected = labels_of_whole(scan);
  const std::vector<semantic::LabelWord> labels = labels_in_parts(scan, three_parts());
  ASSERT_EQ(labels.size(), expected.size());
  std::size_t same = 0;
  for (std::size_t j = 0; j < labels.size(); ++j) {
    same += semantic::semantic_id(labels[j]) == semantic::semantic_id(expected[j]) ? 1U : 0U;
  }
  EXPECT_GT(static_cast<double>(same), 0.98 * static_cast<double>(labels.size()));
  // No part leaves points unlabelled that the whole scan labels.
  std::size_t unlabelled = 0, unlabelled_whole = 0;
  for (std::size_t j = 0; j < labels.size(); ++j) {
    unlabelled += semantic::semantic_id(labels[j]) == semantic::kUnlabeled ? 1U : 0U;
    unlabelled_whole += semantic::semantic_id(expected[j]) == semantic::kUnlabeled ? 1U : 0U;
  }
  EXPECT_EQ(unlabelled, unlabelled_whole);
}

// The road is seeded straight ahead and behind only. A part that sees neither (here 60-120 and
// 240-300 deg past the first firing, i.e. to the sides) gets its road from the part before it,
// whose road in the margin they share seeds its own.
TEST(SectorLabelling, TheRoadGrowsOnFromPartToPart) {
  const Scan scan = street_in_firing_order();
  const std::vector<semantic::LabelWord> expected = labels_of_whole(scan);
  const std::vector<semantic::LabelWord> labels =
      labels_in_parts(scan, SectorConfig{{60.0F, 120.0F, 240.0F, 300.0F}, 10.0F});
  std::size_t road = 0, road_whole = 0;
  for (std::size_t j = 0; j < labels.size(); ++j) {
    const std::uint32_t turned = azimuth_from_start_cdeg(scan, j);
    if (turned < 6000 || turned >= 12000) continue;  // the second part's core
    road += semantic::semantic_id(labels[j]) == semantic::kRoad ? 1U : 0U;
    road_whole += semantic::semantic_id(expected[j]) == semantic::kRoad ? 1U : 0U;
  }
  ASSERT_GT(road_whole, 1000U);
  EXPECT_GT(static_cast<double>(road), 0.99 * static_cast<double>(road_whole));
}

TEST(SectorLabelling, ReadyOncePastAPartsContext) {
  SectorLabelling parts({}, three_parts());
  EXPECT_EQ(parts.ready_at_cdeg(), (std::vector<std::uint32_t>{17000, 33000}));
  SectorLabelling wide({}, SectorConfig{{150.0F, 350.0F}, 20.0F});  // the second's context wraps: at the end
  EXPECT_EQ(wide.ready_at_cdeg(), (std::vector<std::uint32_t>{17000}));
}

TEST(SectorLabelling, PartEndsAreParsedAndChecked) {
  EXPECT_EQ(labeller::parse_core_ends_deg("150 310"), (std::vector<float>{150.0F, 310.0F}));
  EXPECT_EQ(labeller::parse_core_ends_deg(" 90, 200.5 "), (std::vector<float>{90.0F, 200.5F}));
  EXPECT_TRUE(labeller::parse_core_ends_deg("").empty());
  const auto refused = [](const char* text, const char* says) {
    try {
      labeller::parse_core_ends_deg(text);
      ADD_FAILURE() << "'" << text << "' was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  refused("310 150", "increase");
  refused("0 150", "increase");
  refused("150 360", "increase");
  refused("150 abc", "'abc' is not a number");
  refused("150 1e", "'1e' is not a number");
  EXPECT_THROW(SectorLabelling({}, SectorConfig{{150.0F}, 180.0F}), std::invalid_argument);
}

// The label source keeps the parts of the scan label_arrived() began; another scan's label()
// starts over, so a scan the decoder dropped after some of its parts leaves nothing behind.
TEST(SectorLabelling, TheSourceStartsOverForAnotherScan) {
  const Scan scan = street_in_firing_order();
  labeller::RuleBasedSource source({}, three_parts());
  semantic::ScanLabels expected;
  source.label(scan, expected);

  Scan other = scan;
  other.sequence = scan.sequence + 1;
  std::reverse(other.points.begin(), other.points.end());  // other points, other parts
  source.label_arrived(other);
  semantic::ScanLabels labels;
  source.label(scan, labels);
  EXPECT_EQ(labels.words, expected.words);

  Scan first_half = scan;
  first_half.points.resize(scan.points.size() / 2 + scan.points.size() / 4);
  source.label_arrived(first_half);
  EXPECT_EQ(source.sectors().parts_at_finish(), 3U);  // of the last label()
  source.label(scan, labels);
  EXPECT_EQ(source.sectors().parts_at_finish(), 2U);
  EXPECT_EQ(labels.words, expected.words);
}

}  // namespace
}  // namespace saloam
