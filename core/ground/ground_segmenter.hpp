#pragma once
// Ground segmentation by concentric-zone plane fitting, the method of Patchwork++ (Lee, Lim,
// Myung, RA-L 2022) reimplemented for the range image, stateless from scan to scan:
// per bin, remove vertical walls near the sensor (R-VPF), fit a plane to the lowest points
// and grow it (R-GPF), then accept the bin by uprightness, elevation and flatness (GLE) and
// revert flat elevated bins by their ring's flatness statistics (the within-scan half of TGR).

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/ground/concentric_zones.hpp"
#include "core/ground/plane_fit.hpp"
#include "core/parallel/helper_thread.hpp"
#include "core/range_image/range_image.hpp"

namespace saloam::ground {

struct GroundConfig {
  float sensor_height_m = 1.723F;        ///< LiDAR origin above the road under the vehicle (KITTI: 1.723)
  ZoneLayout zones;                      ///< bins: ranges in m, rings and sectors per zone
  int min_bin_points = 10;               ///< bins with fewer points get no plane of their own
  int seed_points = 20;                  ///< lowest points averaged into the seed height
  float seed_height_m = 0.125F;          ///< seeds: points below the seed height plus this
  float seed_floor_m = 0.35F;            ///< seeds: not more than this below the inner ring's ground ...
  float seed_floor_per_m = 0.02F;        ///< ... plus this per metre of range (reflections are not seeds)
  float max_extrapolated_slope = 0.1F;   ///< a reference plane carried into the next ring: at most this dz/dr
  int reference_sector_reach = 2;        ///< a bin without ground borrows from accepted bins this many sectors away
  float inlier_distance_m = 0.125F;      ///< ground: signed distance to the bin plane below this
  int fit_iterations = 3;                ///< plane re-fits on the inliers
  float wall_seed_height_m = 0.25F;      ///< R-VPF seed margin, m
  float wall_inlier_distance_m = 0.1F;   ///< R-VPF: points this close to a vertical seed plane are walls
  float min_uprightness = 0.707F;        ///< normal z of a ground plane (cos 45 deg)
  int elevation_rings = 4;               ///< the innermost rings checked for elevation and flatness
  std::array<float, 4> max_elevation_m{0.4F, 0.5F, 0.6F, 0.7F};  ///< bin mean above -sensor height
  std::array<float, 4> max_flatness_m2{0.0005F, 0.000725F, 0.001F, 0.001F};  ///< smallest eigenvalue
  float revert_sigmas = 1.5F;            ///< revert an elevated bin flatter than ring mean + this * stdev
  float max_line_ratio = 8.0F;           ///< ... unless its inliers are a line (eigenvalue 2 / eigenvalue 1)
  int revert_dense_points = 1500;        ///< a bin this dense and flatter than inlier_distance^2 reverts
};

enum class BinState : std::uint8_t {
  kEmpty,       ///< no points
  kSparse,      ///< fewer than min_bin_points
  kGround,      ///< accepted
  kReverted,    ///< elevated but flat: accepted by the ring's flatness statistics
  kNotUpright,  ///< plane steeper than min_uprightness
  kAbove,       ///< plane does not pass below the sensor
  kElevated,    ///< elevated and not flat enough to revert
};

bool is_accepted(BinState s);

/// The local ground under a bin: a bin's own plane if it was accepted, else the reference of
/// an accepted neighbour in its ring or of its inner neighbour. Inside [inner_m, outer_m] the plane itself; beyond, the plane with its
/// slope limited (a tilted patch of verge must not send the ground metres up or down a ring
/// later): z = a x + b y + c, |(a, b)| <= GroundConfig::max_extrapolated_slope.
struct GroundReference {
  Plane plane;
  float inner_m = 0.0F;
  float outer_m = 1e30F;
  float a = 0.0F, b = 0.0F, c = 0.0F;
  /// Ground height under (x, y), horizontal range r_xy = |(x, y)|.
  float height_at(float x, float y, float r_xy) const {
    if (r_xy >= inner_m && r_xy <= outer_m) return plane.height_at(x, y);
    return a * x + b * y + c;
  }
};

struct GroundResult {
  std::vector<std::uint8_t> ground;    ///< per scan point: 1 = ground
  std::vector<float> height_m;         ///< per scan point: z above the local ground reference, m
  std::vector<Plane> bin_plane;        ///< per bin: the fitted plane (valid for kGround .. kElevated)
  std::vector<BinState> bin_state;     ///< per bin
  std::vector<GroundReference> reference;  ///< per bin: own plane if accepted, else a neighbour's
};

class GroundSegmenter {
 public:
  /// With a `helper` (which must outlive this), each ring's bins are fitted in two halves, one
  /// on it: the bins of a ring depend only on the ring inside it. Same result as one thread.
  explicit GroundSegmenter(const GroundConfig& config = {}, parallel::HelperThread* helper = nullptr);
  const GroundConfig& config() const { return config_; }
  const ConcentricZones& zones() const { return zones_; }
  /// Segments the placed points of `image`; `out` is resized to image.point_count().
  void segment(const range_image::RangeImage& image, GroundResult& out);

 private:
  struct BinFit {
    Plane plane;
    bool valid = false;
    std::vector<std::uint32_t> inliers;  ///< scan point indices below plane + inlier_distance
  };
  // What one thread needs of its own to fit bins.
  struct FitScratch {
    std::vector<std::uint32_t> candidates, kept;
    std::vector<float> z;
  };
  void fit_bin(const range_image::RangeImage& image, int bin, const GroundReference& prior, FitScratch& scratch,
               BinFit& fit) const;
  /// Mean z of the lowest points: the seed height; NaN if there are none.
  float seed_height(const range_image::RangeImage& image, std::span<const std::uint32_t> points,
                    std::vector<float>& z) const;

  GroundConfig config_;
  parallel::HelperThread* helper_;
  ConcentricZones zones_;
  std::vector<std::int32_t> bin_of_;           ///< per point, -1 outside the zones
  std::vector<std::uint32_t> bin_begin_;       ///< bin_count + 1 offsets into bin_points_
  std::vector<std::uint32_t> bin_points_;
  std::array<std::vector<std::uint32_t>, 2> bin_cursor_;  ///< counting sort, per half: counts, then cursors, per bin
  FitScratch here_, helper_scratch_;
  std::vector<BinFit> ring_fits_;              ///< fits of the bins of the current ring
};

}  // namespace saloam::ground
