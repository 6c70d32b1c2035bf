#pragma once
// Segmentation of the non-ground points on the range image (Bogoslavskyi and Stachniss,
// "Fast range image-based segmentation of sparse 3D laser scans for online operation",
// IROS 2016): two neighbouring returns belong to one object when the angle beta between the
// line joining them and the ray of the farther one exceeds a threshold. Neighbours are the
// next returns along the ring and the returns of the ring above within one column. A surface
// seen at a grazing angle (a wall along the street) has a small beta everywhere; along a ring
// it is still joined where a return continues the straight line of the two before it.

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/parallel/helper_thread.hpp"
#include "core/range_image/range_image.hpp"

namespace saloam::labeller {

struct ClusteringConfig {
  float min_beta_deg = 10.0F;     ///< connect neighbours whose beta angle exceeds this
  float max_gap_m = 1.0F;         ///< ... and who are closer than this (a sanity bound)
  float near_gap_m = 0.2F;        ///< neighbours closer than this (+ per metre of range) always connect:
  float near_gap_per_m = 0.01F;   ///< corners and grazing surfaces, where beta is small
  float max_bend_deg = 12.0F;     ///< along a ring, a return continuing the line of the two before it
  float max_spacing_growth = 2.5F;  ///< ... with a step at most this many times the previous one connects
  int ring_lookahead = 2;         ///< along a ring, try the next this many returns
  int max_column_gap = 3;         ///< along a ring, only returns this many columns apart or less
  int ring_reach = 2;             ///< rows above also tried (1 = the next ring only)
};

/// Segment id per point: -1 for points that were not to be clustered.
struct Clusters {
  std::vector<std::int32_t> segment;  ///< per scan point
  std::int32_t count = 0;             ///< segments 0 .. count - 1, numbered by first point in range-image order
};

class RangeClustering {
 public:
  /// With a `helper` (which must outlive this), the upper half of the rows is linked on it.
  explicit RangeClustering(const ClusteringConfig& config = {}, parallel::HelperThread* helper = nullptr);
  /// Clusters the placed points i with mask[i] != 0.
  void cluster(const range_image::RangeImage& image, std::span<const std::uint8_t> mask, Clusters& out);

 private:
  /// Links the returns of row r to their neighbours along the ring and in the rows above; a
  /// link into a row at or beyond `row_end` is not made but kept in `crossing`.
  void link_row(const range_image::RangeImage& image, std::span<const std::uint8_t> mask, int r, int row_end,
                std::vector<std::pair<std::uint32_t, std::uint32_t>>& crossing);
  bool connected(const range_image::RangeImage& image, std::uint32_t a, std::uint32_t b) const;
  /// b continues the line from h through a, with a comparable step.
  bool continues(const range_image::RangeImage& image, std::uint32_t h, std::uint32_t a, std::uint32_t b) const;
  std::uint32_t find(std::uint32_t i);
  void unite(std::uint32_t a, std::uint32_t b);

  ClusteringConfig config_;
  parallel::HelperThread* helper_;
  float tan_beta_ = 0.0F;
  float max_gap2_ = 0.0F;
  float cos_bend_ = 1.0F;
  std::vector<std::uint32_t> parent_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> crossing_;  ///< links from the lower half into the upper
};

}  // namespace saloam::labeller
