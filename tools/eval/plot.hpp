#pragma once
// saloam-eval's PNG (cairo): left, both trajectories from above with the estimate coloured by
// its APE translation error and a colour bar; right, that error against the distance travelled.
// The plane follows the frame: x-z for the KITTI camera frame (y points down), x-y for LiDAR.

#include <filesystem>

#include "core/eval/evaluation.hpp"
#include "tools/eval/report.hpp"

namespace saloam::eval_tool {

/// Sizes the layout and cairo can draw (cairo's image surfaces end at 32767 pixels).
inline constexpr int kMinPlotWidthPx = 400;
inline constexpr int kMinPlotHeightPx = 300;
inline constexpr int kMaxPlotSidePx = 16384;

struct PlotConfig {
  int width_px = 1600;  ///< image width, pixels
  int height_px = 800;  ///< image height, pixels
};

/// Writes the PNG; throws std::runtime_error naming the path when cairo cannot.
void write_plot(const eval::Evaluation& evaluation, const RunInfo& run, const std::filesystem::path& path,
                const PlotConfig& config = {});

}  // namespace saloam::eval_tool
