#pragma once
// Pole-like parts of segments: a trunk under a canopy or a pole in a hedge is one segment with
// its surroundings, but on each ring it is a short run of returns, and the runs of successive
// rings stack on one vertical axis. Stacks tall enough are labelled pole-like, per point.

#include <cstdint>
#include <span>
#include <vector>

#include "core/labeller/range_clustering.hpp"
#include "core/range_image/range_image.hpp"

namespace saloam::labeller {

struct PoleConfig {
  float max_width_m = 0.6F;       ///< a run narrower than this along its ring can be a pole section
  float max_step_m = 0.25F;       ///< consecutive returns of a run at most this far apart
  float max_offset_m = 0.25F;     ///< runs of adjacent rings whose centres are this close stack
  float min_span_m = 1.2F;        ///< a stack at least this tall (z) is pole-like ...
  int min_runs = 3;               ///< ... with at least this many runs
  float max_foot_m = 1.0F;        ///< ... starting at most this high above the ground
  float min_depth_step_m = 0.3F;  ///< a run's ring neighbours are this much farther (or ground, or missing)
  int max_side_gap_columns = 2;   ///< a neighbour more columns away than this counts as missing
};

/// Per point: index of its pole-like stack, or -1.
struct PoleStacks {
  std::vector<std::int32_t> stack;  ///< per scan point
  struct Stack {
    std::int32_t segment = -1;
    float top_m = 0.0F;             ///< highest point above the ground
    float foot_m = 0.0F;            ///< lowest point above the ground
    int points = 0;
  };
  std::vector<Stack> stacks;
};

class PoleDetector {
 public:
  explicit PoleDetector(const PoleConfig& config = {}) : config_(config) {}
  void detect(const range_image::RangeImage& image, const Clusters& clusters, std::span<const float> height_m,
              PoleStacks& out);

 private:
  struct Run {
    std::int32_t segment = -1;
    int row = 0;
    std::uint32_t first = 0, last = 0;  ///< positions in image.order()
    float cx = 0.0F, cy = 0.0F;         ///< centre, m
    float zmin = 0.0F, zmax = 0.0F;     ///< height above ground
    bool narrow = false;
  };
  std::uint32_t find(std::uint32_t r);
  bool stands_out(const range_image::RangeImage& image, const Clusters& clusters, std::uint32_t begin,
                  std::uint32_t end, std::uint32_t first, std::uint32_t last) const;

  PoleConfig config_;
  std::vector<Run> runs_;
  std::vector<std::int32_t> run_of_;   ///< per point
  std::vector<std::uint32_t> parent_;  ///< union-find over runs
  std::vector<std::int32_t> stack_of_root_;
};

}  // namespace saloam::labeller
