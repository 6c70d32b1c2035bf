// Feature extraction: geometric mode against a direct re-implementation of A-LOAM's
// scanRegistration loop on a real KITTI scan; the culling limits and invariants in both modes;
// the semantic candidate rules; the voxel filter.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include "core/features/feature_extractor.hpp"
#include "core/kitti/kitti_scan.hpp"
#include "core/preprocess/filter.hpp"
#include "tests/support/test_data.hpp"

namespace saloam::features {
namespace {

using preprocess::LabelledPoint;

const char* const kScan0 = "semantickitti_seq00/sequences/00/velodyne/000000.bin";
const char* const kLabel0 = "semantickitti_seq00/sequences/00/labels/000000.label";

std::vector<LabelledPoint> filtered_frame(const std::filesystem::path& bin, const std::filesystem::path& label) {
  const Scan scan = kitti::to_scan(kitti::read_velodyne_bin(bin));
  std::vector<std::uint32_t> labels;
  auto kind = preprocess::LabelKind::kNone;
  if (!label.empty()) {
    labels = kitti::read_label_file(label, scan.points.size());
    kind = preprocess::LabelKind::kWithMotion;
  }
  preprocess::Filter filter;
  std::vector<LabelledPoint> kept;
  preprocess::FilterCounters counters;
  EXPECT_EQ(filter.run(scan, labels, kind, kept, counters), preprocess::FilterResult::kOk);
  return kept;
}

// A-LOAM's scanRegistration selection, written out directly: rings concatenated, curvature
// by the 10-neighbour sum, six sectors, a full sort per sector, picking and suppression.
struct ReferenceFeatures {
  std::vector<std::uint32_t> sharp, edges, flat, less_flat_candidates;  // source indices
};
ReferenceFeatures aloam_reference(const std::vector<LabelledPoint>& kept) {
  std::vector<LabelledPoint> cloud;
  std::vector<std::ptrdiff_t> start, end;  // signed: a short ring has end < start
  for (std::uint8_t ring = 0; ring < 64; ++ring) {
    start.push_back(static_cast<std::ptrdiff_t>(cloud.size()) + 5);
    for (const auto& p : kept) {
      if (p.ring == ring) cloud.push_back(p);
    }
    end.push_back(static_cast<std::ptrdiff_t>(cloud.size()) - 6);
  }
  const std::size_t n = cloud.size();
  std::vector<double> curvature(n, 0.0);
  std::vector<int> picked(n, 0), label(n, 0);
  for (std::size_t i = 5; i + 5 < n; ++i) {
    double d[3] = {0, 0, 0};
    for (int k = -5; k <= 5; ++k) {
      const auto& p = cloud[i + k];
      const double w = k == 0 ? -10.0 : 1.0;
      d[0] += w * p.x_m;
      d[1] += w * p.y_m;
      d[2] += w * p.z_m;
    }
    curvature[i] = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  }
  const auto gap = [&](std::size_t a, std::size_t b) {
    const double dx = cloud[a].x_m - cloud[b].x_m, dy = cloud[a].y_m - cloud[b].y_m, dz = cloud[a].z_m - cloud[b].z_m;
    return static_cast<float>(dx * dx + dy * dy + dz * dz) > 0.05F;
  };
  const auto suppress = [&](std::size_t ind) {
    picked[ind] = 1;
    for (int l = 1; l <= 5 && !gap(ind + l, ind + l - 1); ++l) picked[ind + l] = 1;
    for (int l = 1; l <= 5 && !gap(ind - l, ind - l + 1); ++l) picked[ind - l] = 1;
  };
  ReferenceFeatures ref;
  for (int r = 0; r < 64; ++r) {
    if (end[r] < start[r] + 6) continue;
    for (int j = 0; j < 6; ++j) {
      const auto sp = static_cast<std::size_t>(start[r] + (end[r] - start[r]) * j / 6);
      const auto ep = static_cast<std::size_t>(start[r] + (end[r] - start[r]) * (j + 1) / 6 - 1);
      std::vector<std::size_t> order;
      for (std::size_t k = sp; k <= ep; ++k) order.push_back(k);
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return std::tie(curvature[a], a) < std::tie(curvature[b], b);
      });
      int largest = 0;
      for (auto k = order.rbegin(); k != order.rend(); ++k) {
        if (picked[*k] != 0 || !(curvature[*k] > 0.1)) continue;
        if (++largest <= 2) ref.sharp.push_back(cloud[*k].source_index);
        if (largest > 20) break;
        ref.edges.push_back(cloud[*k].source_index);
        label[*k] = 1;
        suppress(*k);
      }
      int smallest = 0;
      for (const std::size_t k : order) {
        if (picked[k] != 0 || !(curvature[k] < 0.1)) continue;
        label[k] = -1;
        ref.flat.push_back(cloud[k].source_index);
        if (++smallest >= 4) break;
        suppress(k);
      }
      for (std::size_t k = sp; k <= ep; ++k) {
        if (label[k] <= 0) ref.less_flat_candidates.push_back(cloud[k].source_index);
      }
    }
  }
  return ref;
}

std::vector<std::uint32_t> sources(const std::vector<FeaturePoint>& points) {
  std::vector<std::uint32_t> out;
  for (const auto& p : points) out.push_back(p.source_index);
  return out;
}

FeatureSet geometric_features(const std::vector<LabelledPoint>& kept) {
  FeatureConfig config;
  config.mode = FeatureMode::kGeometric;
  FeatureExtractor extractor(config);
  FeatureSet set;
  extractor.extract(kept, 0, set);
  return set;
}

TEST(FeatureExtractor, GeometricModeIsAloamOnARealScan) {
  SALOAM_REQUIRE_DATA(bin, kScan0);
  const auto kept = filtered_frame(bin, {});
  const FeatureSet set = geometric_features(kept);
  const ReferenceFeatures ref = aloam_reference(kept);
  EXPECT_EQ(sources(set.sharp_edges), ref.sharp);
  EXPECT_EQ(sources(set.edges), ref.edges);
  EXPECT_EQ(sources(set.flat_planes), ref.flat);
  // A-LOAM's numbers on an HDL-64E scan: about 640 sharp, 5000 less sharp, 1500 flat.
  EXPECT_GT(set.sharp_edges.size(), 500U);
  EXPECT_GT(set.flat_planes.size(), 1200U);
  // Less flat: every candidate lies in exactly one voxel centroid's voxel; fewer after voxels.
  EXPECT_LT(set.planes.size(), ref.less_flat_candidates.size());
  EXPECT_GT(set.planes.size(), ref.less_flat_candidates.size() / 10);
}

void expect_invariants(const FeatureSet& set, const FeatureConfig& config) {
  for (const auto* cloud : {&set.sharp_edges, &set.edges, &set.flat_planes, &set.planes}) {
    EXPECT_TRUE(std::is_sorted(cloud->begin(), cloud->end(), [](const auto& a, const auto& b) { return a.ring < b.ring; }));
  }
  const auto edges = sources(set.edges);
  const std::set<std::uint32_t> edge_set(edges.begin(), edges.end());
  EXPECT_EQ(edge_set.size(), edges.size());
  for (const auto i : sources(set.sharp_edges)) EXPECT_TRUE(edge_set.count(i)) << i;
  for (const auto i : sources(set.flat_planes)) EXPECT_FALSE(edge_set.count(i)) << i;
  // Per ring: at most 6 sectors' worth.
  std::map<int, int> sharp, less, flat;
  for (const auto& p : set.sharp_edges) ++sharp[p.ring];
  for (const auto& p : set.edges) ++less[p.ring];
  for (const auto& p : set.flat_planes) ++flat[p.ring];
  const auto sectors = static_cast<int>(config.sectors_per_ring);
  for (const auto& [ring, n] : sharp) EXPECT_LE(n, sectors * static_cast<int>(config.max_sharp_per_sector)) << ring;
  for (const auto& [ring, n] : less) EXPECT_LE(n, sectors * static_cast<int>(config.max_edges_per_sector)) << ring;
  for (const auto& [ring, n] : flat) EXPECT_LE(n, sectors * static_cast<int>(config.max_flat_per_sector)) << ring;
}

TEST(FeatureExtractor, SemanticModeTakesCandidatesFromLabels) {
  SALOAM_REQUIRE_DATA(bin, kScan0);
  SALOAM_REQUIRE_DATA(label, kLabel0);
  const auto kept = filtered_frame(bin, label);
  FeatureConfig config;
  FeatureExtractor extractor(config);
  FeatureSet set;
  extractor.extract(kept, 0, set);
  expect_invariants(set, config);
  std::map<std::uint16_t, int> edge_ids, plane_ids;
  for (const auto& p : set.edges) ++edge_ids[semantic::semantic_id(p.label)];
  for (const auto& p : set.planes) ++plane_ids[semantic::semantic_id(p.label)];
  for (const auto& [id, n] : edge_ids) {
    const bool allowed = id == semantic::kPole || id == semantic::kTrafficSign || id == semantic::kTrunk ||
                         id == semantic::kBuilding || id == semantic::kFence || id == semantic::kOtherStructure;
    EXPECT_TRUE(allowed) << semantic::class_name(id) << " x" << n;
  }
  for (const auto& [id, n] : plane_ids) {
    const bool allowed = semantic::is_ground(id) || id == semantic::kBuilding || id == semantic::kFence;
    EXPECT_TRUE(allowed) << semantic::class_name(id) << " x" << n;
  }
  EXPECT_GT(edge_ids[semantic::kPole] + edge_ids[semantic::kTrunk] + edge_ids[semantic::kTrafficSign], 50);
  EXPECT_GT(plane_ids[semantic::kRoad], 1000);
  EXPECT_GT(plane_ids[semantic::kBuilding], 1000);
  for (const auto& p : set.planes) EXPECT_EQ(p.group, semantic::label_group(semantic::semantic_id(p.label)));

  // Ablation switch: parked cars as features.
  config.candidates.movable_as_features = true;
  FeatureExtractor with_cars(config);
  FeatureSet set_with_cars;
  with_cars.extract(kept, 0, set_with_cars);
  EXPECT_GT(set_with_cars.planes.size(), set.planes.size());
}

TEST(FeatureExtractor, GeometricModeInvariantsAndDeterminism) {
  SALOAM_REQUIRE_DATA(bin, kScan0);
  const auto kept = filtered_frame(bin, {});
  FeatureConfig config;
  config.mode = FeatureMode::kGeometric;
  const FeatureSet first = geometric_features(kept);
  expect_invariants(first, config);
  // The input order between rings does not matter; a second run is identical.
  std::vector<LabelledPoint> reversed_rings;
  for (int ring = 63; ring >= 0; --ring) {
    for (const auto& p : kept) {
      if (p.ring == ring) reversed_rings.push_back(p);
    }
  }
  FeatureExtractor extractor(config);
  FeatureSet second;
  extractor.extract(reversed_rings, 0, second);
  EXPECT_EQ(sources(first.edges), sources(second.edges));
  EXPECT_EQ(sources(first.flat_planes), sources(second.flat_planes));
  ASSERT_EQ(first.planes.size(), second.planes.size());
  for (std::size_t i = 0; i < first.planes.size(); ++i) {
    EXPECT_EQ(first.planes[i].x_m, second.planes[i].x_m);
  }
}

TEST(Candidates, StructureBoundariesAndExclusions) {
  const std::uint16_t ids[] = {semantic::kBuilding, semantic::kBuilding, semantic::kFence, semantic::kFence,
                               semantic::kVegetation, semantic::kOtherStructure, semantic::kRoad, semantic::kPole,
                               semantic::kUnlabeled, semantic::kCar};
  std::vector<LabelledPoint> ring;
  for (const auto id : ids) ring.push_back(LabelledPoint{.label = semantic::make_label(id)});
  std::vector<std::uint8_t> bits(ring.size());
  semantic_candidates(ring, CandidateRules{}, bits);
  const std::vector<std::uint8_t> expected{kPlaneCandidate, kPlaneCandidate | kEdgeCandidate,
                                           kPlaneCandidate | kEdgeCandidate, kPlaneCandidate, 0, 0, kPlaneCandidate,
                                           kEdgeCandidate, 0, 0};
  EXPECT_EQ(bits, expected);
  semantic_candidates(ring, CandidateRules{.movable_as_features = true}, bits);
  EXPECT_EQ(bits.back(), kEdgeCandidate | kPlaneCandidate);
}

TEST(VoxelFilter, OneCentroidPerVoxelAndGroup) {
  std::vector<LabelledPoint> points;
  const auto add = [&](float x, float y, semantic::LabelGroup group, float s) {
    points.push_back(LabelledPoint{.x_m = x, .y_m = y, .z_m = 0.05F, .sweep_fraction = s,
                                   .source_index = static_cast<std::uint32_t>(points.size()), .group = group});
  };
  add(0.01F, 0.01F, semantic::LabelGroup::kGround, 0.0F);
  add(0.09F, 0.05F, semantic::LabelGroup::kGround, 0.5F);  // same 0.2 m voxel
  add(0.30F, 0.05F, semantic::LabelGroup::kGround, 1.0F);  // next voxel
  add(0.05F, 0.05F, semantic::LabelGroup::kStructure, 1.0F);  // same place, other group
  add(-0.05F, 0.05F, semantic::LabelGroup::kGround, 1.0F);  // negative side: its own voxel
  const std::vector<std::uint32_t> all{0, 1, 2, 3, 4};
  VoxelFilter filter;
  VoxelFilter::GroupVoxels voxels;
  voxels.fill(0.2F);
  std::vector<LabelledPoint> out;
  filter.run(points, all, voxels, true, out);
  ASSERT_EQ(out.size(), 4U);
  const auto first = std::find_if(out.begin(), out.end(), [](const auto& p) { return p.source_index == 0; });
  ASSERT_NE(first, out.end());
  EXPECT_FLOAT_EQ(first->x_m, 0.05F);
  EXPECT_FLOAT_EQ(first->y_m, 0.03F);
  EXPECT_FLOAT_EQ(first->sweep_fraction, 0.25F);
  // Without groups (geometric mode) the structure point joins the ground voxel.
  out.clear();
  filter.run(points, all, voxels, false, out);
  EXPECT_EQ(out.size(), 3U);
}

// The filter against a plain one (a std::map of voxels, sums in point order) on random points
// with runs along a line, both signs, every group: with 0.2 m voxels the runs are sorted as
// packed words, with 1 mm voxels over a kilometre the packed fields do not fit in a word and the
// (key, run) pairs are sorted instead. Same voxels, same order, same first points.
TEST(VoxelFilter, SameVoxelsInTheSameOrderAsAPlainMapWhicheverSort) {
  std::mt19937 rng(7);
  for (const auto& [voxel, extent_m] : {std::pair{0.2F, 60.0F}, std::pair{0.001F, 500.0F}}) {
    for (const bool by_group : {true, false}) {
      std::uniform_real_distribution<float> coordinate(-extent_m, extent_m);
      std::uniform_int_distribution<int> group(0, semantic::kLabelGroupCount - 1);
      std::vector<LabelledPoint> points;
      for (int line = 0; line < 300; ++line) {
        const float x = coordinate(rng), y = coordinate(rng), z = coordinate(rng) / 20.0F;
        const auto g = static_cast<semantic::LabelGroup>(group(rng));
        for (int k = 0; k < 8; ++k) {  // consecutive points a few centimetres apart: runs
          points.push_back(LabelledPoint{.x_m = x + 0.03F * static_cast<float>(k), .y_m = y, .z_m = z,
                                         .sweep_fraction = static_cast<float>(points.size() % 10) / 10.0F,
                                         .source_index = static_cast<std::uint32_t>(points.size()), .group = g});
        }
        if (line % 7 == 0) points.push_back(points[points.size() / 2]);  // back into an earlier voxel
      }
      std::vector<std::uint32_t> selected;
      for (std::uint32_t i = 0; i < points.size(); i += 1 + i % 3) selected.push_back(i);
      VoxelFilter::GroupVoxels voxels;
      voxels.fill(voxel);
      std::vector<LabelledPoint> out;
      VoxelFilter filter;
      filter.run(points, selected, voxels, by_group, out);

      struct Sum {
        std::uint32_t first = 0, count = 0;
        double x = 0, y = 0, z = 0;
      };
      std::map<std::tuple<int, std::int64_t, std::int64_t, std::int64_t>, Sum> plain;
      const float inverse = 1.0F / voxel;
      for (const std::uint32_t i : selected) {
        const LabelledPoint& p = points[i];
        const int g = static_cast<int>(by_group ? p.group : semantic::LabelGroup::kInvalid);
        const auto cell = [&](float v) { return static_cast<std::int64_t>(std::floor(v * inverse)); };
        auto [it, added] = plain.try_emplace({g, cell(p.x_m), cell(p.y_m), cell(p.z_m)}, Sum{.first = i});
        ++it->second.count;
        it->second.x += p.x_m;
        it->second.y += p.y_m;
        it->second.z += p.z_m;
      }
      ASSERT_EQ(out.size(), plain.size()) << voxel << " m voxels";
      std::size_t k = 0;
      for (const auto& [key, sum] : plain) {
        const LabelledPoint& c = out[k++];
        EXPECT_EQ(c.source_index, points[sum.first].source_index);
        EXPECT_NEAR(c.x_m, sum.x / sum.count, 1e-4);
        EXPECT_NEAR(c.y_m, sum.y / sum.count, 1e-4);
        EXPECT_NEAR(c.z_m, sum.z / sum.count, 1e-4);
      }
    }
  }
}

TEST(FeatureExtractor, EmptyAndShortInput) {
  FeatureExtractor extractor;
  FeatureSet set;
  extractor.extract({}, 3, set);
  EXPECT_EQ(set.size(), 0U);
  EXPECT_EQ(set.scan_sequence, 3U);
  std::vector<LabelledPoint> short_ring(16, LabelledPoint{.x_m = 10.0F, .label = semantic::make_label(semantic::kRoad)});
  extractor.extract(short_ring, 4, set);  // below A-LOAM's minimum ring length: skipped
  EXPECT_EQ(set.size(), 0U);
}

}  // namespace
}  // namespace saloam::features
