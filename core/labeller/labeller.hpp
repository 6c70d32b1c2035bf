#pragma once
// The rule-based labeller: SemanticKITTI ids for every point of a scan, in real time, without
// a neural network. Range image -> ground (concentric-zone planes) -> outliers -> segments of
// the rest (range-image clustering) -> each segment named by its shape and texture.

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/ground/ground_segmenter.hpp"
#include "core/labeller/ground_classes.hpp"
#include "core/labeller/range_clustering.hpp"
#include "core/labeller/point_roughness.hpp"
#include "core/labeller/pole_detector.hpp"
#include "core/labeller/segment_classifier.hpp"
#include "core/labeller/segment_features.hpp"
#include "core/labeller/texture_vote.hpp"
#include "core/parallel/helper_thread.hpp"
#include "core/range_image/range_image.hpp"
#include "core/scan/scan.hpp"
#include "core/semantic/semantic_class.hpp"

namespace saloam::labeller {

struct OutlierConfig {
  float below_ground_m = 1.0F;           ///< this far below the local ground: a reflection (multipath)
  float below_ground_per_m = 0.02F;      ///< ... plus this per metre of range (the ground is less sure far away)
  float isolation_radius_m = 0.5F;       ///< no other return this close in the window: isolated
  float isolation_radius_per_m = 0.02F;  ///< ... plus this per metre of range (returns spread with range)
  int window_rows = 1;                   ///< window: rows either side
  int window_columns = 2;                ///< window: columns either side
};

/// Ground returns at the foot of a wall or a car body: the returns of the next `rings` rings
/// above stand on the same spot, higher (a vertical surface rising from it); they are not ground.
struct FootConfig {
  bool enabled = true;
  float max_offset_m = 0.05F;   ///< horizontal range of the returns above within this of the foot
  int rings = 1;                ///< how many rings above must stand on it
};

/// A wall no taller than a truck whose foot stands on the road is a vehicle's side: a truck or a
/// van seen side-on from the next lane shows no end, so it is as thin as a wall, and as smooth
/// (on the highway the rules had called 69 % of the moving trucks' points building, and the
/// map kept them). Buildings stand behind a sidewalk or off the road.
struct RoadVehicleConfig {
  bool enabled = true;
  float min_road_fraction = 0.8F;  ///< of the ground returns just below the segment's foot
  int min_ground_votes = 5;        ///< columns where the return below the foot is ground
};

/// Texture thresholds grow with range: the chord spans more surface and the noise grows.
struct TextureConfig {
  float smooth_max_m = 0.012F;           ///< ring roughness below this (+ per metre): smooth surface
  float smooth_max_per_m = 0.0005F;
  float rough_min_m = 0.02F;             ///< ring roughness above this (+ per metre): foliage-like
  float rough_min_per_m = 0.0015F;
};

/// Segments where smooth and rough surfaces meet (a hedge against a wall) are labelled point by
/// point: structure where smooth returns dominate the window around the point, vegetation where
/// rough ones do.
struct MixedSegmentConfig {
  int min_points = 50;          ///< smaller segments keep one class
  float min_fraction = 0.15F;   ///< both smooth and rough fractions at least this
  int half_rows = 4;            ///< vote window: rows either side
  int half_columns = 8;         ///< vote window: columns either side
};

struct LabellerConfig {
  /// 2: a helper thread names the ground (curbs, road) while the calling thread names the
  /// segments, the two independent halves after the ground split; 1: all on the calling thread.
  /// Same labels either way.
  std::uint32_t threads = 2;
  range_image::RangeImageConfig range_image;
  ground::GroundConfig ground;
  FootConfig feet;
  RoadVehicleConfig road_vehicles;
  OutlierConfig outliers;
  RoughnessConfig roughness;
  TextureConfig texture;
  ClusteringConfig clustering;
  ClassifierConfig classifier;
  MixedSegmentConfig mixed;
  PoleConfig poles;
  GroundClassConfig ground_classes;
};

/// Time per stage of the last label() call, milliseconds (steady clock).
struct LabellerTimings {
  double group_ms = 0.0;      ///< points grouped by ring, and the labels back to the scan's order
  double range_image_ms = 0.0;
  double ground_ms = 0.0;
  double segments_ms = 0.0;   ///< outliers, roughness, curbs, clustering, then segments (features, rules, poles) || ground classes
  double classify_ms = 0.0;   ///< label words
  double total_ms() const { return group_ms + range_image_ms + ground_ms + segments_ms + classify_ms; }
  LabellerTimings& operator+=(const LabellerTimings& o) {
    group_ms += o.group_ms;
    range_image_ms += o.range_image_ms;
    ground_ms += o.ground_ms;
    segments_ms += o.segments_ms;
    classify_ms += o.classify_ms;
    return *this;
  }
};

class RuleBasedLabeller {
 public:
  explicit RuleBasedLabeller(const LabellerConfig& config = {});
  const LabellerConfig& config() const { return config_; }

  /// One label word per point of `scan` (semantic id; instance id = segment for movable
  /// classes). Reuses its storage: no allocation once buffers have grown to the scan size.
  /// `road_seeds` (empty, or one per point): points known to be road (labelled so with more of
  /// the scan around them), from which the road grows as from the returns ahead and behind.
  void label(const Scan& scan, std::vector<semantic::LabelWord>& out, std::span<const std::uint8_t> road_seeds = {});

  const LabellerTimings& timings() const { return timings_; }
  // The intermediate results of the last call, for tools and tests: indexed like the scan's
  // points grouped by ring (image_index() says where each scan point went).
  const range_image::RangeImage& image() const { return image_; }
  const ground::GroundResult& ground() const { return ground_result_; }
  const Clusters& clusters() const { return clusters_; }
  const std::vector<SegmentFeatures>& segment_features() const { return features_; }
  /// Index in the image (and in the results above) of the scan's point j.
  std::span<const std::uint32_t> image_index() const { return image_index_; }

 private:
  void group_by_ring(const Scan& scan);
  /// Labels the image's points, which are the scan's grouped by ring.
  void label_grouped(const Scan& scan, std::vector<semantic::LabelWord>& out);
  void release_feet();
  void describe_rows();
  void mark_outliers(int first_row, int end_row);
  void compute_texture(int row_begin, int row_end);
  void name_segments();
  void find_vehicles_on_the_road();

  LabellerConfig config_;
  std::unique_ptr<parallel::HelperThread> helper_;  // threads >= 2
  std::vector<std::uint32_t> image_index_;     // the scan's points grouped by ring: image index of scan point j
  std::array<std::uint32_t, 256> ring_slot_{};  // counting sort by ring (one byte): counts, then cursors
  std::vector<semantic::LabelWord> grouped_labels_;
  ground::GroundSegmenter ground_;
  RangeClustering clustering_;
  SegmentFeatureExtractor extractor_;
  range_image::RangeImage image_;
  ground::GroundResult ground_result_;
  Clusters clusters_;
  std::vector<SegmentFeatures> features_;
  std::vector<std::uint8_t> outlier_;
  std::array<std::vector<std::uint32_t>, 2> feet_;  // found on the even rows, on the odd
  std::vector<std::uint8_t> cell_not_ground_;         // per range-image cell: a return that is not ground
  std::array<std::vector<std::uint32_t>, 2> foot_candidates_;  // release_feet(): ground with such a cell above
  std::vector<std::uint8_t> mask_;
  std::vector<std::uint8_t> group_;
  std::vector<float> roughness_;
  std::vector<std::uint8_t> texture_;
  std::vector<std::uint16_t> segment_class_;
  std::vector<std::uint8_t> segment_mixed_;
  std::vector<std::uint8_t> vehicle_side_;       // per segment: a wall that may be a vehicle's side
  std::vector<std::uint32_t> ground_votes_;      // per segment: returns below its foot that are ground ...
  std::vector<std::uint32_t> road_votes_;        // ... and road
  TextureVote vote_;
  PoleDetector poles_;
  PoleStacks pole_stacks_;
  GroundClassifier ground_classifier_;
  std::vector<std::uint8_t> ground_rough_;
  std::vector<std::uint16_t> ground_class_;
  std::vector<std::uint8_t> road_seeds_;  // label()'s, indexed like the image
  LabellerTimings timings_;
};

}  // namespace saloam::labeller
