// The rule-based labeller on the real SemanticKITTI scans (sequence 00, frames 0-1 with
// ground truth, 2-5 without): a regression gate on the figures recorded in BENCHMARK.md
// (## Labeller), with a small margin; skipped without the data.

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>

#include "core/kitti/kitti_scan.hpp"
#include "core/labeller/label_source_factory.hpp"
#include "core/labeller/labeller.hpp"
#include "core/semantic/label_metrics.hpp"
#include "core/semantic/precomputed_labels.hpp"
#include "tests/support/test_data.hpp"

namespace saloam {
namespace {

using semantic::ScoredClass;

std::string frame_path(const char* folder, int frame, const char* extension) {
  char name[96];
  std::snprintf(name, sizeof(name), "semantickitti_seq00/sequences/00/%s/%06d.%s", folder, frame, extension);
  return name;
}

// Figures recorded in BENCHMARK.md (## Labeller) for frames 0 and 1; the gate allows a small
// margin below them (floating point across compilers, not a licence to regress).
struct Recorded {
  double ground_f1, precision, recall, building, vegetation, vehicle, pole_like, mean_iou, road, sidewalk, terrain;
};
constexpr Recorded kRecorded[2] = {
    {99.28, 99.04, 99.53, 59.1, 51.4, 73.6, 29.7, 53.4, 75.3, 52.6, 31.4},
    {99.15, 98.81, 99.50, 59.0, 50.7, 71.0, 38.0, 54.7, 56.2, 8.8, 28.0},
};
constexpr double kGroundMargin = 0.05;  // percentage points
constexpr double kIouMargin = 0.5;

class LabellerKitti : public ::testing::TestWithParam<int> {};

TEST_P(LabellerKitti, FiguresDoNotFallBelowTheRecord) {
  const int frame = GetParam();
  SALOAM_REQUIRE_DATA(bin, frame_path("velodyne", frame, "bin"));
  SALOAM_REQUIRE_DATA(label, frame_path("labels", frame, "label"));
  const auto points = kitti::read_velodyne_bin(bin);
  const auto truth = kitti::read_label_file(label, points.size());
  labeller::RuleBasedLabeller labeller;
  std::vector<semantic::LabelWord> labels;
  labeller.label(kitti::to_scan(points, static_cast<std::uint64_t>(frame)), labels);
  const semantic::LabelScore s = semantic::score_labels(truth, labels);
  const Recorded& r = kRecorded[frame];
  const auto iou = [&](ScoredClass c) { return s.classes[static_cast<std::size_t>(c)].iou_pct(); };
  EXPECT_GE(s.ground.f1_pct(), r.ground_f1 - kGroundMargin);
  EXPECT_GE(s.ground.precision_pct(), r.precision - kGroundMargin);
  EXPECT_GE(s.ground.recall_pct(), r.recall - kGroundMargin);
  EXPECT_GE(iou(ScoredClass::kBuilding), r.building - kIouMargin);
  EXPECT_GE(iou(ScoredClass::kVegetation), r.vegetation - kIouMargin);
  EXPECT_GE(iou(ScoredClass::kVehicle), r.vehicle - kIouMargin);
  EXPECT_GE(iou(ScoredClass::kPoleLike), r.pole_like - kIouMargin);
  EXPECT_GE(s.mean_iou_pct(), r.mean_iou - kIouMargin);
  const auto kind = [&](semantic::GroundKind k) { return s.ground_kinds[static_cast<std::size_t>(k)].iou_pct(); };
  EXPECT_GE(kind(semantic::GroundKind::kRoad), r.road - kIouMargin);
  EXPECT_GE(kind(semantic::GroundKind::kSidewalk), r.sidewalk - kIouMargin);
  EXPECT_GE(kind(semantic::GroundKind::kTerrain), r.terrain - kIouMargin);
  // Patchwork++ with its default KITTI parameters scores 98.85 and 98.73 on these frames.
  EXPECT_GT(s.ground.f1_pct(), frame == 0 ? 98.85 : 98.73);
}

INSTANTIATE_TEST_SUITE_P(Frames, LabellerKitti, ::testing::Values(0, 1));

// The four unlabelled frames: plausible label shares, every id known, deterministic.
TEST(LabellerKitti, UnlabelledFramesArePlausible) {
  for (int frame = 2; frame <= 5; ++frame) {
    SALOAM_REQUIRE_DATA(bin, frame_path("velodyne", frame, "bin"));
    const Scan scan = kitti::to_scan(kitti::read_velodyne_bin(bin), static_cast<std::uint64_t>(frame));
    labeller::RuleBasedLabeller labeller;
    labeller::LabellerConfig one_thread;
    one_thread.threads = 1;
    labeller::RuleBasedLabeller alone(one_thread);
    std::vector<semantic::LabelWord> labels, again, single;
    labeller.label(scan, labels);
    labeller.label(scan, again);
    alone.label(scan, single);
    EXPECT_EQ(labels, again) << "frame " << frame;
    EXPECT_EQ(labels, single) << "frame " << frame << ": the helper thread changed the labels";
    std::map<std::uint16_t, std::size_t> count;
    for (auto w : labels) ++count[semantic::semantic_id(w)];
    std::size_t ground = 0;
    for (const auto& [id, n] : count) {
      EXPECT_TRUE(semantic::is_known(id)) << id;
      if (semantic::is_ground(id)) ground += n;
    }
    const double n = static_cast<double>(labels.size());
    // Frames 0-1 are 56-57 % ground in truth and the car moves 0.7 m per frame.
    EXPECT_GT(static_cast<double>(ground) / n, 0.50) << "frame " << frame;
    EXPECT_LT(static_cast<double>(ground) / n, 0.65) << "frame " << frame;
    EXPECT_GT(static_cast<double>(count[semantic::kBuilding]) / n, 0.05) << "frame " << frame;
    EXPECT_GT(static_cast<double>(count[semantic::kVegetation]) / n, 0.10) << "frame " << frame;
    EXPECT_GT(static_cast<double>(count[semantic::kCar]) / n, 0.01) << "frame " << frame;
    EXPECT_LT(static_cast<double>(count[semantic::kOutlier]) / n, 0.01) << "frame " << frame;
  }
}

// The precomputed source reads the real ground truth by scan index.
TEST(LabellerKitti, KittiLabelFilesSourceReadsTheRealLabels) {
  SALOAM_REQUIRE_DATA(bin, frame_path("velodyne", 1, "bin"));
  SALOAM_REQUIRE_DATA(label, frame_path("labels", 1, "label"));
  const auto points = kitti::read_velodyne_bin(bin);
  labeller::LabelSourceConfig config;
  config.kind = labeller::LabelSourceKind::kKittiLabelFiles;
  config.path = bin.parent_path().parent_path();
  auto source = labeller::make_label_source(config);
  semantic::ScanLabels out;
  source->label(kitti::to_scan(points, 1), out);
  EXPECT_EQ(out.words, kitti::read_label_file(label, points.size()));
  EXPECT_TRUE(out.carries_motion);
  EXPECT_THROW(source->label(kitti::to_scan(points, 2), out), semantic::LabelSourceError);  // no 000002.label
}

}  // namespace
}  // namespace saloam
