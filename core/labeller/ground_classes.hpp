#pragma once
// Which kind of ground: road, sidewalk or terrain (SemanticKITTI 40, 48, 72).
// - Terrain is rough ground (grass, gravel): rough returns dominate the window around it.
// - Road is the smooth ground reachable from under the vehicle without crossing a curb: grown
//   over level ring and column neighbours from the returns just ahead of and behind the
//   vehicle. Level means near the road height carried along the growth (a running mean), so
//   that the road cannot creep up a curb's face a centimetre at a time. Curb returns are found along a ring, where returns are centimetres apart: the
//   ground within a few decimetres of them spans a curb's height. Growth never enters them.
// - Smooth ground that the road does not reach is sidewalk.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/range_image/cell_counts.hpp"
#include "core/range_image/range_image.hpp"

namespace saloam::labeller {

struct GroundClassConfig {
  float curb_min_m = 0.06F;          ///< ground along a ring spanning at least this height ...
  float curb_radius_m = 0.3F;        ///< ... within this arc length of a return makes it a curb return
  float column_max_step_m = 0.03F;   ///< growing: at most this far from the carried road height ...
  float road_slope = 0.02F;          ///< ... plus this per metre of horizontal distance
  float column_max_run_m = 3.0F;     ///< ... over at most this distance
  float max_step_slope = 0.25F;      ///< a step across rings steeper than this (and above the noise) is a curb face
  float step_noise_m = 0.015F;       ///< height steps below this are noise, whatever their slope
  float ring_max_gap_m = 1.0F;       ///< growing along a ring: neighbours at most this far apart
  float level_gain = 0.2F;           ///< the carried road height moves this share towards each new return
  int seed_rings = 3;                ///< seeds: ground returns of the lowest rings ...
  float seed_half_angle_deg = 20.0F; ///< ... straight ahead or behind, within this angle
  int terrain_half_rows = 2;         ///< terrain where rough returns dominate this window ...
  int terrain_half_columns = 6;      ///< ... of ground returns
  float terrain_min_fraction = 0.5F; ///< rough share of the window's ground returns
};

class GroundClassifier {
 public:
  explicit GroundClassifier(const GroundClassConfig& config = {}) : config_(config) {}
  /// The curb returns among the ground: begin_curbs(), then find_curbs() for every row, in
  /// parts that may run at once on two threads (`part` 0 and 1: each has its working arrays);
  /// then classify() with the same image and ground.
  void begin_curbs(const range_image::RangeImage& image);
  void find_curbs(const range_image::RangeImage& image, std::span<const std::uint8_t> ground, int row_begin,
                  int row_end, int part);
  /// Per point of the last find_curbs(): 1 for a curb return.
  std::span<const std::uint8_t> curbs() const { return curb_; }
  /// ground_class[i] for points with ground[i] != 0 (others untouched); rough[i] marks ground
  /// returns whose ring roughness is that of foliage; road_seeds[i] (empty, or per point) ones
  /// the road grows from besides those ahead and behind.
  void classify(const range_image::RangeImage& image, std::span<const std::uint8_t> ground,
                std::span<const std::uint8_t> rough, std::span<const std::uint8_t> road_seeds,
                std::vector<std::uint16_t>& ground_class);

 private:
  /// One part's working arrays of find_curbs(), for one ring at a time.
  struct CurbScratch {
    std::vector<std::uint32_t> index;         ///< the ring's ground returns, in ring order
    std::vector<float> arc;                   ///< their arc length along the ring (and a sentinel)
    std::vector<std::uint32_t> first, last;   ///< each one's window (into index)
    std::vector<std::vector<float>> z_max, z_min;  ///< sparse tables of z (z_max[0]: z itself)
  };
  void grow_road(const range_image::RangeImage& image, std::span<const std::uint8_t> ground,
                 std::span<const std::uint8_t> terrain, std::span<const std::uint8_t> road_seeds);

  static constexpr std::uint8_t kClosed = 0, kOpen = 1, kRoad = 2;

  GroundClassConfig config_;
  std::vector<std::uint8_t> curb_;   ///< per point: a curb return
  std::vector<std::uint8_t> state_;  ///< per point: kClosed, kOpen or kRoad (grow_road)
  std::vector<float> level_;  ///< carried road height of road returns
  std::vector<std::uint8_t> terrain_;
  std::vector<std::uint32_t> queue_;
  std::array<CurbScratch, 2> curb_scratch_;  ///< per part of find_curbs()
  range_image::CellCounts ground_counts_, rough_counts_;  ///< ground returns, rough ground returns
};

}  // namespace saloam::labeller
