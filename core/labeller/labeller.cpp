#include "core/labeller/labeller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

namespace saloam::labeller {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point& t) {
  const auto now = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - t).count();
  t = now;
  return ms;
}

}  // namespace

RuleBasedLabeller::RuleBasedLabeller(const LabellerConfig& config)
    : config_(config),
      helper_(config.threads >= 2 ? std::make_unique<parallel::HelperThread>("saloam-label2") : nullptr),
      ground_(config.ground, helper_.get()),
      clustering_(config.clustering, helper_.get()),
      poles_(config.poles),
      ground_classifier_(config.ground_classes) {}

// Each point's test reads the ground and the coordinates of its window, and writes its own flag.
void RuleBasedLabeller::mark_outliers(int first_row, int end_row) {
  const OutlierConfig& c = config_.outliers;
  const std::span<const std::uint32_t> order = image_.order();
  for (std::uint32_t q = image_.row_begin(first_row); q < image_.row_begin(end_row); ++q) {
    const std::uint32_t i = order[q];
    if (ground_result_.ground[i]) continue;
    const float r = image_.range(i);
    if (ground_result_.height_m[i] < -(c.below_ground_m + c.below_ground_per_m * image_.range_xy(i))) {
      outlier_[i] = 1;
      continue;
    }
    const float radius = c.isolation_radius_m + c.isolation_radius_per_m * r;
    const float radius2 = radius * radius;
    const auto near = [&](std::uint32_t j) {
      const float dx = image_.x(j) - image_.x(i), dy = image_.y(j) - image_.y(i), dz = image_.z(j) - image_.z(i);
      return dx * dx + dy * dy + dz * dz < radius2;
    };
    // Most returns have a ring neighbour close by: check those before the window.
    const std::uint32_t k = image_.position(i);
    const std::uint32_t row_begin = image_.row_begin(image_.row(i)), row_end = image_.row_end(image_.row(i));
    if ((k > row_begin && near(image_.order()[k - 1])) || (k + 1 < row_end && near(image_.order()[k + 1]))) continue;
    const int row = image_.row(i);
    const int col = image_.column(i);
    bool neighbour = false;
    for (int dr = -c.window_rows; dr <= c.window_rows && !neighbour; ++dr) {
      const int rr = row + dr;
      if (rr < 0 || rr >= image_.rows()) continue;
      for (int dc = -c.window_columns; dc <= c.window_columns && !neighbour; ++dc) {
        for (std::uint32_t j : image_.cell(rr, image_.wrap_column(col + dc))) {
          if (j != i && near(j)) {
            neighbour = true;
            break;
          }
        }
      }
    }
    if (!neighbour) outlier_[i] = 1;
  }
}

// The return of row r nearest in azimuth to `azimuth`, within one column of c; -1 if none.
static std::int64_t nearest_in_row(const range_image::RangeImage& image, int r, int c, float azimuth) {
  std::int64_t best = -1;
  float best_d = 1e9F;
  for (int dc = -1; dc <= 1; ++dc) {
    for (std::uint32_t j : image.cell(r, image.wrap_column(c + dc))) {
      const float d = std::fabs(image.azimuth(j) - azimuth);
      if (d < best_d) {
        best_d = d;
        best = j;
      }
    }
  }
  return best;
}

// On two threads, one taking the even rows and one the odd (the ground is mostly in the lower
// rows): each finds its feet, and only then are they released (a foot's test reads the ground
// below the wall, which must not change under it).
//
// A wall's return above a foot is the nearest of the three cells above it and is not ground, so
// where those cells hold only ground (or nothing) there is no wall: most of the ground. A byte
// per cell says whether it holds a return that is not ground (from the ground before any foot is
// released), and the search for the nearest return runs only where one of the three does.
void RuleBasedLabeller::release_feet() {
  const FootConfig& c = config_.feet;
  if (!c.enabled) return;
  const std::span<const std::uint32_t> order = image_.order();
  const int columns = image_.columns();
  cell_not_ground_.assign(static_cast<std::size_t>(image_.rows()) * static_cast<std::size_t>(columns), 0);
  // In two halves of the rows: each writes its own rows' cells.
  parallel::for_halves(helper_.get(), static_cast<std::size_t>(image_.rows()), [&](std::size_t begin, std::size_t end) {
    for (std::uint32_t k = image_.row_begin(static_cast<int>(begin)); k < image_.row_begin(static_cast<int>(end)); ++k) {
      const std::uint32_t i = order[k];
      if (!ground_result_.ground[i]) {
        cell_not_ground_[static_cast<std::size_t>(image_.row(i)) * static_cast<std::size_t>(columns) + image_.column(i)] = 1;
      }
    }
  });
  const auto not_ground_above = [&](int r, int column) {
    const std::uint8_t* const row = cell_not_ground_.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(columns);
    return (row[image_.wrap_column(column - 1)] | row[column] | row[image_.wrap_column(column + 1)]) != 0;
  };
  // First the ground returns with a cell holding a return that is not ground above them, in a
  // loop that makes no call (so that it keeps its pointers in registers), then the full test of
  // those few.
  const auto find = [&](int first_row, std::vector<std::uint32_t>& candidates, std::vector<std::uint32_t>& feet) {
    const std::uint32_t* const ord = order.data();
    const std::uint8_t* const ground = ground_result_.ground.data();
    candidates.resize(order.size());
    std::uint32_t* const candidate = candidates.data();
    std::size_t count = 0;
    for (int r = first_row; r + c.rings < image_.rows(); r += 2) {
      const std::uint32_t end = image_.row_end(r);
      for (std::uint32_t k = image_.row_begin(r); k < end; ++k) {
        const std::uint32_t i = ord[k];
        if (ground[i] && not_ground_above(r + 1, image_.column(i))) candidate[count++] = i;
      }
    }
    feet.clear();
    for (std::size_t n = 0; n < count; ++n) {
      const std::uint32_t i = candidate[n];
      const int r = image_.row(i);
      std::uint32_t below = i;
      bool wall = true;
      for (int up = 1; up <= c.rings && wall; ++up) {
        if (up > 1 && !not_ground_above(r + up, image_.column(i))) {  // the ring above: known
          wall = false;
          break;
        }
        const std::int64_t j = nearest_in_row(image_, r + up, image_.column(i), image_.azimuth(i));
        wall = j >= 0 && !ground[static_cast<std::size_t>(j)] &&
               std::fabs(image_.range_xy(static_cast<std::uint32_t>(j)) - image_.range_xy(below)) < c.max_offset_m &&
               image_.z(static_cast<std::uint32_t>(j)) > image_.z(below);
        if (wall) below = static_cast<std::uint32_t>(j);
      }
      if (wall) feet.push_back(i);
    }
  };
  parallel::fork_join(
      helper_.get(), [&] { find(0, foot_candidates_[0], feet_[0]); }, [&] { find(1, foot_candidates_[1], feet_[1]); });
  for (const std::vector<std::uint32_t>& feet : feet_) {
    for (std::uint32_t i : feet) ground_result_.ground[i] = 0;
  }
}

// Per row, what the rows' returns say of themselves: outliers, roughness and texture, curbs.
// Each reads the ground (and the coordinates of its window) and writes the row's own entries;
// the roughness reads the outlier flags of its own ring only. So two threads can take half of
// the rows each, split at half of the returns: the lower rows hold most of the ground (curbs),
// the upper most of the objects (outliers), and the roughness follows the returns.
void RuleBasedLabeller::describe_rows() {
  const std::size_t n = image_.point_count();
  outlier_.assign(n, 0);
  mask_.assign(n, 0);
  group_.assign(n, 0);
  roughness_.assign(n, kNoRoughness);
  texture_.assign(n, kTextureUnknown);
  ground_rough_.assign(n, 0);
  ground_classifier_.begin_curbs(image_);
  const int split = image_.middle_row();
  const auto rows = [&](int first_row, int end_row, int part) {
    mark_outliers(first_row, end_row);
    compute_texture(first_row, end_row);
    ground_classifier_.find_curbs(image_, ground_result_.ground, first_row, end_row, part);
  };
  parallel::fork_join(helper_.get(), [&] { rows(0, split, 0); }, [&] { rows(split, image_.rows(), 1); });
}

// Roughness of objects and of the ground in one pass, each from its own returns; objects get a
// texture (smooth, rough), the ground a rough flag (grass, gravel).
void RuleBasedLabeller::compute_texture(int row_begin, int row_end) {
  using namespace semantic;
  const std::span<const std::uint32_t> order = image_.order();
  const std::uint32_t begin = image_.row_begin(row_begin), end = image_.row_begin(row_end);
  for (std::uint32_t q = begin; q < end; ++q) {
    const std::uint32_t i = order[q];
    mask_[i] = !ground_result_.ground[i] && !outlier_[i];
    group_[i] = ground_result_.ground[i] ? 2 : mask_[i];
  }
  compute_roughness(image_, group_, config_.roughness, row_begin, row_end, roughness_);
  const TextureConfig& tex = config_.texture;
  for (std::uint32_t q = begin; q < end; ++q) {
    const std::uint32_t i = order[q];
    const float r = roughness_[i];
    if (r < 0.0F) continue;
    const float range = image_.range(i);
    if (group_[i] == 2) {
      ground_rough_[i] = r > tex.rough_min_m + tex.rough_min_per_m * range ? 1 : 0;
      continue;
    }
    if (r < tex.smooth_max_m + tex.smooth_max_per_m * range) {
      texture_[i] = kSmooth;
    } else if (r > tex.rough_min_m + tex.rough_min_per_m * range) {
      texture_[i] = kRough;
    }
  }
}

// The rest: range-image segments (clustered before), each named by its shape and texture
// (mixed ones get a vote per point), and pole-like stacks.
void RuleBasedLabeller::name_segments() {
  using namespace semantic;
  extractor_.compute(image_, clusters_, ground_result_.height_m, texture_, features_);
  segment_class_.resize(features_.size());
  segment_mixed_.resize(features_.size());
  bool any_mixed = false;
  const MixedSegmentConfig& mixed = config_.mixed;
  for (std::size_t s = 0; s < features_.size(); ++s) {
    const SegmentFeatures& f = features_[s];
    const std::uint16_t id = classify_segment(f, config_.classifier);
    segment_class_[s] = id;
    const bool splittable = id == kBuilding || id == kVegetation || id == kFence || id == kOtherObject;
    segment_mixed_[s] = splittable && f.count >= mixed.min_points && f.smooth_fraction >= mixed.min_fraction &&
                        f.rough_fraction >= mixed.min_fraction;
    any_mixed = any_mixed || segment_mixed_[s];
  }
  if (any_mixed) vote_.build(image_, texture_);
  poles_.detect(image_, clusters_, ground_result_.height_m, pole_stacks_);
}

// Walls that may be a vehicle's side (shape as the classifier's vehicles, but thin) become
// vehicles when the returns just below their foot, column by column, are road. Runs once the
// ground's classes are known.
void RuleBasedLabeller::find_vehicles_on_the_road() {
  using namespace semantic;
  const RoadVehicleConfig& c = config_.road_vehicles;
  const ClassifierConfig& k = config_.classifier;
  if (!c.enabled) return;
  const std::size_t segments = features_.size();
  vehicle_side_.assign(segments, 0);
  bool any = false;
  for (std::size_t s = 0; s < segments; ++s) {
    const SegmentFeatures& f = features_[s];
    const bool wall = segment_class_[s] == kBuilding || segment_class_[s] == kFence;
    vehicle_side_[s] = wall && !segment_mixed_[s] && f.height_min_m < k.vehicle_max_foot_m &&
                       f.rough_fraction < k.vehicle_max_rough_fraction && f.length_m > k.car_min_length_m &&
                       f.length_m < k.truck_max_length_m && f.height_max_m > k.car_min_top_m &&
                       f.height_max_m < k.truck_max_top_m;
    any = any || vehicle_side_[s];
  }
  if (!any) return;
  ground_votes_.assign(segments, 0);
  road_votes_.assign(segments, 0);
  for (int r = 1; r < image_.rows(); ++r) {
    for (std::uint32_t i : image_.row_points(r)) {
      const std::int32_t s = clusters_.segment[i];
      if (s < 0 || !vehicle_side_[static_cast<std::size_t>(s)]) continue;
      const auto below = image_.cell(r - 1, image_.column(i));
      if (below.empty() || !ground_result_.ground[below.front()]) continue;  // not the foot, or hidden
      ++ground_votes_[static_cast<std::size_t>(s)];
      if (ground_class_[below.front()] == kRoad) ++road_votes_[static_cast<std::size_t>(s)];
    }
  }
  for (std::size_t s = 0; s < segments; ++s) {
    if (!vehicle_side_[s] || ground_votes_[s] < static_cast<std::uint32_t>(c.min_ground_votes) ||
        static_cast<float>(road_votes_[s]) < c.min_road_fraction * static_cast<float>(ground_votes_[s])) {
      continue;
    }
    segment_class_[s] = features_[s].height_max_m > k.car_max_top_m ? kTruck : kCar;
  }
}

// Every stage walks the range image ring by ring and reads each return through its index: in
// the decoder's order a ring's returns are one firing (64 points) apart, and so are their
// coordinates in memory. The image therefore holds the points grouped by ring (a stable
// counting sort: within a ring the firing order is the azimuth order), which makes those reads
// sequential and cuts the labeller's time by a quarter. The labels are the same: every stage
// walks the image's order, which the grouping does not change.
void RuleBasedLabeller::label(const Scan& scan, std::vector<semantic::LabelWord>& out,
                              std::span<const std::uint8_t> road_seeds) {
  auto t = Clock::now();
  group_by_ring(scan);
  road_seeds_.clear();
  if (!road_seeds.empty()) {
    road_seeds_.resize(scan.points.size());
    for (std::size_t j = 0; j < road_seeds.size(); ++j) road_seeds_[image_index_[j]] = road_seeds[j];
  }
  double group_ms = ms_since(t);
  label_grouped(scan, grouped_labels_);
  t = Clock::now();
  out.resize(grouped_labels_.size());
  for (std::size_t j = 0; j < out.size(); ++j) out[j] = grouped_labels_[image_index_[j]];
  timings_.group_ms = group_ms + ms_since(t);
}

// A stable counting sort by ring, on this thread: in halves on the helper it took longer (the
// helper, asleep since the last scan, takes longer to wake than a half takes).
void RuleBasedLabeller::group_by_ring(const Scan& scan) {
  ring_slot_.fill(0);
  for (const LidarPoint& p : scan.points) ++ring_slot_[p.ring];
  std::uint32_t slot = 0;
  for (std::uint32_t& s : ring_slot_) slot += std::exchange(s, slot);
  image_index_.resize(scan.points.size());
  for (std::size_t j = 0; j < scan.points.size(); ++j) image_index_[j] = ring_slot_[scan.points[j].ring]++;
}

void RuleBasedLabeller::label_grouped(const Scan& scan, std::vector<semantic::LabelWord>& out) {
  using namespace semantic;
  auto t = Clock::now();
  image_.build(scan, config_.range_image, image_index_, helper_.get());
  timings_.range_image_ms = ms_since(t);
  ground_.segment(image_, ground_result_);
  release_feet();
  timings_.ground_ms = ms_since(t);

  // Outliers, texture and curbs, then the clustering, each on both threads in halves of the
  // rows; then the segments' names here while the ground's classes (road, sidewalk, terrain)
  // are found on the helper. Each part reads the ground split and writes results of its own.
  describe_rows();
  clustering_.cluster(image_, mask_, clusters_);
  parallel::fork_join(
      helper_.get(), [&] { name_segments(); },
      [&] { ground_classifier_.classify(image_, ground_result_.ground, ground_rough_, road_seeds_, ground_class_); });
  find_vehicles_on_the_road();
  timings_.segments_ms = ms_since(t);

  const std::size_t n = image_.point_count();
  const MixedSegmentConfig& mixed = config_.mixed;
  out.assign(n, make_label(kUnlabeled));
  for (std::uint32_t i : image_.order()) {
    if (ground_result_.ground[i]) {
      out[i] = make_label(ground_class_[i]);
    } else if (outlier_[i]) {
      out[i] = make_label(kOutlier);
    } else {
      const std::int32_t s = clusters_.segment[i];
      std::uint16_t id = segment_class_[static_cast<std::size_t>(s)];
      if (segment_mixed_[static_cast<std::size_t>(s)]) {
        const int v = vote_.vote(image_.row(i), image_.column(i), mixed.half_rows, mixed.half_columns);
        if (v > 0) id = kBuilding;
        if (v < 0) id = kVegetation;
      }
      // A pole-like stack inside a larger segment: a trunk under foliage, else a pole.
      const std::uint16_t seg_id = segment_class_[static_cast<std::size_t>(s)];
      if (pole_stacks_.stack[i] >= 0 && (seg_id == kVegetation || seg_id == kBuilding || seg_id == kFence || seg_id == kOtherObject)) {
        id = seg_id == kVegetation ? kTrunk : kPole;
      }
      const auto instance = static_cast<std::uint16_t>(is_movable(id) ? std::min<std::int32_t>(s + 1, 0xFFFF) : 0);
      out[i] = make_label(id, instance);
    }
  }
  timings_.classify_ms = ms_since(t);
}

}  // namespace saloam::labeller
