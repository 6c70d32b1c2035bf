// The labeller's pieces on synthetic scans: ground on a sloped plane, clustering of separated
// boxes, PCA features of a line, a plane and a blob, the labeller's rules, curbs, and the label
// metrics. The range image's own tests are in test_range_image.cpp.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <map>
#include <set>

#include "core/ground/ground_segmenter.hpp"
#include "core/labeller/ground_classes.hpp"
#include "core/labeller/labeller.hpp"
#include "core/labeller/pole_detector.hpp"
#include "core/labeller/range_clustering.hpp"
#include "core/labeller/segment_features.hpp"
#include "core/parallel/helper_thread.hpp"
#include "core/range_image/range_image.hpp"
#include "core/semantic/label_metrics.hpp"
#include "tests/labels/synthetic_scene.hpp"

namespace saloam {
namespace {

using range_image::RangeImage;
using range_image::RangeImageConfig;
using test::point_at;

TEST(Ground, SlopedPlaneIsGroundAndBoxesAreNot) {
  test::SyntheticScene scene;
  scene.slope_x = 0.02F;  // 1.1 deg uphill ahead: 1.4 m up at 70 m
  scene.noise_m = 0.01F;
  scene.boxes.push_back({{8.0F, 3.0F, -1.73F + 8.0F * 0.02F}, {12.0F, 5.0F, 1.0F}});  // a wall-like block
  const Scan scan = test::render(scene);
  RangeImage image;
  image.build(scan);
  ground::GroundSegmenter segmenter;
  ground::GroundResult result;
  segmenter.segment(image, result);
  std::size_t plane = 0, plane_ground = 0, high = 0, high_ground = 0;
  for (std::uint32_t i = 0; i < scan.points.size(); ++i) {
    const LidarPoint& p = scan.points[i];
    const float above = p.z_m - (scene.ground_z_m + scene.slope_x * p.x_m);
    const float r = std::hypot(p.x_m, p.y_m);
    if (std::fabs(above) < 0.05F && r > 3.0F && r < 70.0F) {
      ++plane;
      plane_ground += result.ground[i];
      // Beyond 35 m a bin holds two or three rings and its seeds come from the lowest: the
      // plane's tilt there is less certain (as in Patchwork++), so heights are checked nearer.
      if (r < 35.0F) {
        EXPECT_NEAR(result.height_m[i], above, 0.06F) << p.x_m << " " << p.y_m;
      }
    } else if (above > 0.3F) {
      ++high;
      high_ground += result.ground[i];
    }
  }
  ASSERT_GT(plane, 50000U);
  ASSERT_GT(high, 1000U);
  EXPECT_GT(static_cast<double>(plane_ground) / static_cast<double>(plane), 0.995);
  EXPECT_EQ(high_ground, 0U);
}

TEST(Ground, ReflectionsBelowTheRoadAreNotGround) {
  test::SyntheticScene scene;
  Scan scan = test::render(scene);
  // Mirror a patch of road 2 m down (a reflection off a wet road): never ground, and the
  // labeller calls it an outlier.
  std::size_t mirrored = 0;
  for (auto& p : scan.points) {
    if (p.x_m > 14.0F && p.x_m < 16.0F && std::fabs(p.y_m) < 1.0F && (p.ring % 2) == 0) {
      p.z_m -= 2.0F;
      ++mirrored;
    }
  }
  ASSERT_GT(mirrored, 10U);
  labeller::RuleBasedLabeller labeller;
  std::vector<semantic::LabelWord> labels;
  labeller.label(scan, labels);
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const auto& p = scan.points[i];
    if (p.x_m > 14.0F && p.x_m < 16.0F && std::fabs(p.y_m) < 1.0F && p.z_m < -3.0F) {
      EXPECT_EQ(semantic::semantic_id(labels[i]), semantic::kOutlier);
    }
  }
}

TEST(Clustering, TwoSeparatedBoxesAreTwoSegments) {
  test::SyntheticScene scene;
  scene.boxes.push_back({{10.0F, -3.0F, -1.73F}, {14.0F, -1.0F, 0.5F}});
  scene.boxes.push_back({{10.0F, 1.0F, -1.73F}, {14.0F, 3.0F, 0.5F}});  // 2 m apart, side by side
  const Scan scan = test::render(scene);
  RangeImage image;
  image.build(scan);
  std::vector<std::uint8_t> mask(scan.points.size(), 0);
  std::vector<int> box(scan.points.size(), -1);
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    if (scan.points[i].z_m > -1.6F) box[i] = test::box_of(scene, scan.points[i]);
    mask[i] = box[i] >= 0;
  }
  labeller::RangeClustering clustering;
  labeller::Clusters clusters;
  clustering.cluster(image, mask, clusters);
  // Each segment lies on one box; each box is (almost all) one segment: its front, and its
  // side seen at a grazing angle, where beta is small but the returns continue a line.
  std::map<std::int32_t, std::set<int>> boxes_of_segment;
  std::array<std::map<std::int32_t, int>, 2> segments_of_box;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    if (!mask[i]) {
      EXPECT_EQ(clusters.segment[i], -1);
      continue;
    }
    boxes_of_segment[clusters.segment[i]].insert(box[i]);
    ++segments_of_box[static_cast<std::size_t>(box[i])][clusters.segment[i]];
  }
  for (const auto& [segment, boxes] : boxes_of_segment) EXPECT_EQ(boxes.size(), 1U) << "segment " << segment;
  for (const auto& segments : segments_of_box) {
    int total = 0, largest = 0;
    for (const auto& [segment, n] : segments) {
      total += n;
      largest = std::max(largest, n);
    }
    ASSERT_GT(total, 1000);
    EXPECT_GT(static_cast<double>(largest) / total, 0.97);
  }
}

// Features of a single segment made of the given points (one point per ring and column).
labeller::SegmentFeatures features_of(const std::vector<Eigen::Vector3f>& points) {
  Scan scan;
  for (std::size_t k = 0; k < points.size(); ++k) {
    scan.points.push_back(point_at(points[k].x(), points[k].y(), points[k].z(), static_cast<std::uint8_t>(k % 64)));
  }
  RangeImage image;
  image.build(scan);
  labeller::Clusters clusters;
  clusters.segment.assign(points.size(), 0);
  clusters.count = 1;
  const std::vector<float> height(points.size(), 0.0F);
  const std::vector<std::uint8_t> texture(points.size(), labeller::kSmooth);
  labeller::SegmentFeatureExtractor extractor;
  std::vector<labeller::SegmentFeatures> out;
  extractor.compute(image, clusters, height, texture, out);
  return out.at(0);
}

TEST(SegmentFeatures, LinePlaneAndBlob) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  std::vector<Eigen::Vector3f> line, plane, blob;
  for (int k = 0; k < 400; ++k) {
    line.emplace_back(20.0F + 0.01F * u(rng), 5.0F + 0.01F * u(rng), 3.0F * u(rng));            // vertical pole
    plane.emplace_back(20.0F + 0.005F * u(rng), 5.0F + 2.0F * u(rng), 1.0F + 2.0F * u(rng));    // wall facing x
    blob.emplace_back(20.0F + u(rng), 5.0F + u(rng), 1.0F + u(rng));                            // bush
  }
  const auto l = features_of(line);
  EXPECT_GT(l.linearity, 0.95F);
  EXPECT_GT(std::fabs(l.principal.z()), 0.99F);
  EXPECT_LT(l.length_m, 0.05F);
  const auto p = features_of(plane);
  EXPECT_GT(p.planarity, 0.7F);
  EXPECT_LT(p.linearity, 0.3F);
  EXPECT_LT(p.scattering, 0.01F);
  EXPECT_GT(std::fabs(p.normal.x()), 0.99F);
  EXPECT_NEAR(p.length_m, 4.0F, 0.1F);
  EXPECT_LT(p.width_m, 0.05F);
  const auto b = features_of(blob);
  EXPECT_GT(b.scattering, 0.6F);
  EXPECT_LT(b.linearity, 0.2F);
  EXPECT_NEAR(b.centroid.x(), 20.0F, 0.1F);
  EXPECT_EQ(b.count, 400);
  EXPECT_FLOAT_EQ(b.smooth_fraction, 1.0F);
}

// Labels depend on the scan alone: a labeller that labelled a larger, different scan before
// gives the same words as a fresh one (its buffers are reused, never read stale).
TEST(Labeller, LabelsDoNotDependOnThePreviousScan) {
  test::SyntheticScene street;
  street.noise_m = 0.005F;
  const float g = street.ground_z_m;
  street.boxes.push_back({{6.0F, -4.0F, g + 0.25F}, {10.5F, -2.2F, g + 1.5F}});
  street.boxes.push_back({{12.0F, 6.0F, g}, {12.15F, 6.15F, g + 5.0F}});
  street.boxes.push_back({{-20.0F, -15.0F, g}, {20.0F, -14.5F, g + 8.0F}});
  street.boxes.push_back({{-40.0F, 4.0F, g}, {40.0F, 8.0F, g + 0.12F}});
  test::SyntheticScene other;
  other.columns = 2400;
  other.noise_m = 0.01F;
  other.boxes.push_back({{-8.0F, 3.0F, g}, {-2.0F, 9.0F, g + 3.0F}});
  other.boxes.push_back({{15.0F, -30.0F, g}, {16.0F, 30.0F, g + 12.0F}});
  const Scan a = test::render(street);
  const Scan b = test::render(other, 7);
  ASSERT_GT(b.points.size(), a.points.size());
  labeller::RuleBasedLabeller fresh;
  std::vector<semantic::LabelWord> expected;
  fresh.label(a, expected);
  labeller::RuleBasedLabeller used;
  std::vector<semantic::LabelWord> labels;
  used.label(b, labels);
  used.label(a, labels);
  EXPECT_EQ(labels, expected);
}

// A farm building 100 m off the highway: its returns are too sparse for a texture, and its
// walls on two sides give no single vertical normal. Long and tall, it is a building; a far
// tree crown of the same texture is short, and a textured one is vegetation.
TEST(SegmentRules, FarUntexturedStructureIsABuilding) {
  labeller::SegmentFeatures far;
  far.count = 600;
  far.length_m = 20.0F;
  far.width_m = 10.0F;
  far.height_min_m = 0.3F;
  far.height_max_m = 6.5F;
  far.normal = Eigen::Vector3f::UnitZ();
  far.principal = Eigen::Vector3f::UnitX();
  far.range_m = 100.0F;
  const labeller::ClassifierConfig rules;
  EXPECT_EQ(labeller::classify_segment(far, rules), semantic::kBuilding);
  labeller::ClassifierConfig without = rules;
  without.untextured_min_length_m = 1000.0F;
  EXPECT_EQ(labeller::classify_segment(far, without), semantic::kOtherObject);

  labeller::SegmentFeatures crown = far;
  crown.count = 60;
  crown.length_m = 4.0F;
  crown.width_m = 3.0F;
  EXPECT_EQ(labeller::classify_segment(crown, rules), semantic::kOtherObject);
  crown.rough_fraction = 0.3F;
  EXPECT_EQ(labeller::classify_segment(crown, rules), semantic::kVegetation);
}

// The class most points got (the smallest id on a tie).
std::uint16_t majority(const std::map<std::uint16_t, int>& histogram) {
  std::uint16_t best = 0;
  int n = -1;
  for (const auto& [id, count] : histogram) {
    if (count > n) {
      n = count;
      best = id;
    }
  }
  return best;
}

TEST(Labeller, SyntheticStreetObjects) {
  test::SyntheticScene scene;
  scene.noise_m = 0.005F;
  const float g = scene.ground_z_m;
  scene.boxes.push_back({{6.0F, -4.0F, g + 0.25F}, {10.5F, -2.2F, g + 1.5F}});  // 0: car body, raised on its wheels
  scene.boxes.push_back({{12.0F, 6.0F, g}, {12.15F, 6.15F, g + 5.0F}});        // 1: pole, 15 cm
  scene.boxes.push_back({{-20.0F, -15.0F, g}, {20.0F, -14.5F, g + 8.0F}});     // 2: long tall wall
  const Scan scan = test::render(scene);
  labeller::RuleBasedLabeller labeller;
  std::vector<semantic::LabelWord> labels;
  labeller.label(scan, labels);
  std::array<std::map<std::uint16_t, int>, 3> hist;
  int ground_total = 0, ground_right = 0;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const auto& p = scan.points[i];
    const std::uint16_t id = semantic::semantic_id(labels[i]);
    if (p.z_m > g + 0.2F) {
      const int b = test::box_of(scene, p);
      if (b >= 0) ++hist[static_cast<std::size_t>(b)][id];
    } else if (std::hypot(p.x_m, p.y_m) > 3.0F) {
      ++ground_total;
      ground_right += semantic::is_ground(id);
    }
  }
  EXPECT_EQ(majority(hist[0]), semantic::kCar);
  EXPECT_EQ(majority(hist[1]), semantic::kPole);
  EXPECT_EQ(majority(hist[2]), semantic::kBuilding);
  EXPECT_GT(static_cast<double>(ground_right) / ground_total, 0.99);
  // The car carries an instance id; the wall does not.
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const std::uint16_t id = semantic::semantic_id(labels[i]);
    if (id == semantic::kCar) {
      EXPECT_GT(semantic::instance_id(labels[i]), 0);
    } else if (id == semantic::kBuilding) {
      EXPECT_EQ(semantic::instance_id(labels[i]), 0);
    }
  }
  // Deterministic: the same scan gives the same words.
  std::vector<semantic::LabelWord> again;
  labeller.label(scan, again);
  EXPECT_EQ(again, labels);
}

// The lowest returns on a wall lie within the ground plane's inlier distance, so the ground
// segmenter takes them; the feet rule gives them back to the wall when the rings above them are
// the wall (not ground, at the same horizontal range, higher). Ground in the open, with only
// ground above, stays ground.
TEST(Labeller, AWallsFootIsTheWallNotTheGround) {
  test::SyntheticScene scene;
  scene.noise_m = 0.005F;
  const float g = scene.ground_z_m;
  scene.boxes.push_back({{-20.0F, -12.5F, g}, {20.0F, -12.0F, g + 6.0F}});  // a long wall 12 m to the right
  const Scan scan = test::render(scene);
  const auto count = [&](bool feet) {
    labeller::LabellerConfig config;
    config.feet.enabled = feet;
    labeller::RuleBasedLabeller labeller(config);
    std::vector<semantic::LabelWord> labels;
    labeller.label(scan, labels);
    std::pair<int, int> foot_ground{0, 0}, open_ground{0, 0};  // (points, labelled ground)
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      const auto& p = scan.points[i];
      const bool ground = semantic::is_ground(semantic::semantic_id(labels[i]));
      if (test::box_of(scene, p) == 0 && p.z_m < g + 0.1F) {
        ++foot_ground.first;
        foot_ground.second += ground;
      } else if (p.z_m < g + 0.03F && p.y_m > -10.0F && std::hypot(p.x_m, p.y_m) > 3.0F) {
        ++open_ground.first;
        open_ground.second += ground;
      }
    }
    return std::pair{foot_ground, open_ground};
  };
  const auto [foot_off, open_off] = count(false);
  const auto [foot_on, open_on] = count(true);
  // Measured: without the rule 257 of the wall's 308 lowest returns are ground, with it 131.
  ASSERT_GT(foot_off.first, 200);
  EXPECT_GT(foot_off.second, foot_off.first / 2);
  EXPECT_LT(static_cast<double>(foot_on.second), 0.6 * foot_off.second);
  ASSERT_GT(open_on.first, 50000);
  EXPECT_EQ(open_on.second, open_off.second);
  EXPECT_GT(static_cast<double>(open_on.second) / open_on.first, 0.99);
}

TEST(Labeller, SidewalkBehindACurbIsNotRoad) {
  test::SyntheticScene scene;
  scene.noise_m = 0.005F;
  const float g = scene.ground_z_m;
  scene.boxes.push_back({{-40.0F, 4.0F, g}, {40.0F, 8.0F, g + 0.12F}});     // 12 cm curb, sidewalk on the left
  scene.boxes.push_back({{-40.0F, -8.0F, g}, {40.0F, -4.0F, g + 0.12F}});   // and on the right
  const Scan scan = test::render(scene);
  labeller::RuleBasedLabeller labeller;
  std::vector<semantic::LabelWord> labels;
  labeller.label(scan, labels);
  int road = 0, road_right = 0, walk = 0, walk_right = 0;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const auto& p = scan.points[i];
    const std::uint16_t id = semantic::semantic_id(labels[i]);
    if (std::fabs(p.x_m) > 30.0F || std::hypot(p.x_m, p.y_m) < 3.0F) continue;
    if (std::fabs(p.y_m) < 3.5F && p.z_m < g + 0.03F) {
      ++road;
      road_right += id == semantic::kRoad;
    } else if (std::fabs(p.y_m) > 4.3F && std::fabs(p.y_m) < 7.7F && p.z_m > g + 0.1F) {
      ++walk;
      walk_right += id == semantic::kSidewalk;
    }
  }
  ASSERT_GT(road, 5000);
  ASSERT_GT(walk, 3000);
  EXPECT_GT(static_cast<double>(road_right) / road, 0.97);
  EXPECT_GT(static_cast<double>(walk_right) / walk, 0.90);
}

// A box truck alongside in the next lane shows only its side: as thin and smooth as a wall. On
// the road it is a vehicle (without the rule: building); the same wall behind a curb is a building.
TEST(Labeller, AVehicleSideOnTheRoadIsAVehicleAWallBehindTheCurbIsNot) {
  const auto majority_on = [](const test::SyntheticScene& scene, int box, const labeller::LabellerConfig& config) {
    const Scan scan = test::render(scene);
    labeller::RuleBasedLabeller labeller(config);
    std::vector<semantic::LabelWord> labels;
    labeller.label(scan, labels);
    std::map<std::uint16_t, int> hist;
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      if (test::box_of(scene, scan.points[i]) == box) ++hist[semantic::semantic_id(labels[i])];
    }
    return majority(hist);
  };
  test::SyntheticScene road;
  road.noise_m = 0.005F;
  const float g = road.ground_z_m;
  road.boxes.push_back({{-4.0F, -6.45F, g + 0.55F}, {4.0F, -4.0F, g + 3.3F}});  // 8 m box body above its wheels
  const labeller::LabellerConfig rules;
  // The beams reach only 2 m up its side (the top beam is 2 deg up): a car's height, so a car.
  EXPECT_EQ(majority_on(road, 0, rules), semantic::kCar);
  labeller::LabellerConfig without = rules;
  without.road_vehicles.enabled = false;
  EXPECT_EQ(majority_on(road, 0, without), semantic::kBuilding);

  test::SyntheticScene street;
  street.noise_m = 0.005F;
  street.boxes.push_back({{-40.0F, -9.0F, g}, {40.0F, -4.0F, g + 0.12F}});      // curb and a 5 m sidewalk
  street.boxes.push_back({{-4.0F, -11.45F, g}, {4.0F, -9.0F, g + 3.3F}});      // a shed behind it
  EXPECT_EQ(majority_on(street, 1, rules), semantic::kBuilding);
}

// A curb return is a ground return whose ring neighbours within curb_radius_m of arc length
// (along the ground returns of its ring) span more than curb_min_m in height: the sparse
// tables must give the span a scan of the window gives, on one thread and in halves.
TEST(GroundClasses, CurbsAreTheHeightSpanOfTheirArcWindow) {
  std::mt19937 random(11);
  std::uniform_real_distribution<float> noise(-0.02F, 0.02F), unit(0.0F, 1.0F);
  Scan scan;
  for (int ring = 1; ring < 7; ++ring) {  // row 0 holds no return
    const float radius = 4.0F + 3.0F * static_cast<float>(ring);
    const int returns = 1800 + 37 * ring;
    float step = 0.0F;
    for (int k = 0; k < returns; ++k) {
      if (unit(random) < 0.01F) step = step == 0.0F ? 0.12F : 0.0F;  // curbs up and down
      const float a = 2.0F * std::numbers::pi_v<float> * (static_cast<float>(k) + 0.5F) / static_cast<float>(returns);
      scan.points.push_back(point_at(radius * std::cos(a), -radius * std::sin(a), -1.7F + step + noise(random),
                                     static_cast<std::uint8_t>(ring)));
    }
  }
  RangeImage image;
  image.build(scan);
  std::vector<std::uint8_t> ground(image.point_count());
  for (std::uint8_t& g : ground) g = unit(random) < 0.8F ? 1 : 0;

  const labeller::GroundClassConfig config;
  std::vector<std::uint8_t> expected(image.point_count(), 0);
  std::size_t curbs = 0;
  for (int r = 0; r < image.rows(); ++r) {
    std::vector<std::uint32_t> ring;
    std::vector<float> arc;
    float s = 0.0F;
    for (std::uint32_t i : image.row_points(r)) {
      if (!ground[i]) continue;
      if (!ring.empty()) {
        const float dx = image.x(i) - image.x(ring.back()), dy = image.y(i) - image.y(ring.back());
        s = s + std::sqrt(dx * dx + dy * dy);
      }
      ring.push_back(i);
      arc.push_back(s);
    }
    for (std::size_t k = 0; k < ring.size(); ++k) {
      float top = -1e30F, bottom = 1e30F;
      for (std::size_t q = 0; q < ring.size(); ++q) {
        if (arc[q] < arc[k] - config.curb_radius_m || arc[q] > arc[k] + config.curb_radius_m) continue;
        top = std::max(top, image.z(ring[q]));
        bottom = std::min(bottom, image.z(ring[q]));
      }
      expected[ring[k]] = top - bottom > config.curb_min_m ? 1 : 0;
      curbs += expected[ring[k]];
    }
  }
  ASSERT_GT(curbs, 100U);
  ASSERT_LT(curbs, 5000U);

  parallel::HelperThread helper("test-curbs2");
  for (parallel::HelperThread* h : {static_cast<parallel::HelperThread*>(nullptr), &helper}) {
    labeller::GroundClassifier classifier(config);
    classifier.begin_curbs(image);
    const int split = h != nullptr ? image.middle_row() : image.rows();
    parallel::fork_join(
        h, [&] { classifier.find_curbs(image, ground, 0, split, 0); },
        [&] { classifier.find_curbs(image, ground, split, image.rows(), 1); });
    const std::span<const std::uint8_t> found = classifier.curbs();
    ASSERT_EQ(found.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) ASSERT_EQ(found[i], expected[i]) << "point " << i;
  }
}

TEST(LabelMetrics, PatchworkProtocolAndIoU) {
  using namespace semantic;
  // truth:     road road road veg  veg  car  car  unl  bld  bld
  // predicted: road road car  road bld  car  road road bld  veg
  const std::vector<LabelWord> truth{kRoad, kRoad, kRoad, kVegetation, kVegetation, kCar, kCar, kUnlabeled, kBuilding, kBuilding};
  const std::vector<LabelWord> pred{kRoad, kRoad, kCar, kRoad, kBuilding, kCar, kRoad, kRoad, kBuilding, kVegetation};
  const LabelScore s = score_labels(truth, pred);
  EXPECT_EQ(s.ground.truth, 3U);
  EXPECT_EQ(s.ground.true_positive, 2U);
  EXPECT_EQ(s.ground.predicted, 3U);  // the vegetation and unlabeled points called road do not count
  EXPECT_NEAR(s.ground.precision_pct(), 200.0 / 3.0, 1e-9);
  EXPECT_NEAR(s.ground.recall_pct(), 200.0 / 3.0, 1e-9);
  // building: truth {8, 9}, predicted {4, 8} -> 1 / 3; vehicle: truth {5, 6}, predicted {2, 5} -> 1 / 3.
  EXPECT_NEAR(s.classes[static_cast<int>(ScoredClass::kBuilding)].iou_pct(), 100.0 / 3.0, 1e-9);
  EXPECT_NEAR(s.classes[static_cast<int>(ScoredClass::kVehicle)].iou_pct(), 100.0 / 3.0, 1e-9);
  EXPECT_NEAR(s.classes[static_cast<int>(ScoredClass::kVegetation)].iou_pct(), 0.0, 1e-9);
  EXPECT_TRUE(std::isnan(s.classes[static_cast<int>(ScoredClass::kPoleLike)].iou_pct()));
  EXPECT_NEAR(s.mean_iou_pct(), (100.0 / 3.0 + 100.0 / 3.0 + 0.0) / 3.0, 1e-9);
  // Moving cars are vehicles; trunks and signs are pole-like.
  EXPECT_TRUE(in_scored_class(ScoredClass::kVehicle, kMovingCar));
  EXPECT_TRUE(in_scored_class(ScoredClass::kPoleLike, kTrafficSign));
  EXPECT_FALSE(in_scored_class(ScoredClass::kVehicle, kBicycle));
  EXPECT_THROW(score_labels(truth, std::vector<LabelWord>(3)), std::invalid_argument);
}

TEST(LabelMetrics, GroundKinds) {
  using namespace semantic;
  // truth:     parking road     sidewalk sidewalk terrain  unl
  // predicted: road    sidewalk sidewalk road     sidewalk road
  const std::vector<LabelWord> truth{kParking, kRoad, kSidewalk, kSidewalk, kTerrain, kUnlabeled};
  const std::vector<LabelWord> pred{kRoad, kSidewalk, kSidewalk, kRoad, kSidewalk, kRoad};
  const LabelScore s = score_labels(truth, pred);
  const auto iou = [&](GroundKind k) { return s.ground_kinds[static_cast<std::size_t>(k)].iou_pct(); };
  EXPECT_NEAR(iou(GroundKind::kRoad), 100.0 / 3.0, 1e-9);     // parking is road; {0} of {0, 1, 3}
  EXPECT_NEAR(iou(GroundKind::kSidewalk), 100.0 / 4.0, 1e-9); // {2} of {1, 2, 3, 4}
  EXPECT_NEAR(iou(GroundKind::kTerrain), 0.0, 1e-9);
  EXPECT_NEAR(s.ground.f1_pct(), 100.0, 1e-9);  // all ground either way: the kinds do not enter it
}

}  // namespace
}  // namespace saloam
