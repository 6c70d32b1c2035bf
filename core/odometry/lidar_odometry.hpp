#pragma once
// One scan through filter 1, feature extraction and frame-to-frame odometry: the top of the
// odometry thread. Reads like the method: filter, extract, deskew + register, hand over.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/features/feature_extractor.hpp"
#include "core/odometry/frame_to_frame.hpp"
#include "core/parallel/helper_thread.hpp"
#include "core/preprocess/filter.hpp"
#include "core/scan/scan.hpp"

namespace saloam::odometry {

struct LidarOdometryConfig {
  preprocess::FilterConfig filter;
  features::FeatureConfig features;  ///< features.mode chooses semantic or geometric grouping
  OdometryConfig odometry;
  /// 2: a helper thread takes half of filter 1's gates, of the feature extraction and of the
  /// correspondence searches, which cuts the pose's latency (same features, same poses); 1: all
  /// on the caller.
  std::uint32_t threads = 2;
};

/// Converts a result to the publishers' status bits and degenerate axes.
std::uint32_t to_pose_status(std::uint32_t odometry_status);

class LidarOdometry {
 public:
  explicit LidarOdometry(LidarOdometryConfig config = {});
  const LidarOdometryConfig& config() const { return config_; }

  /// Processes one scan: estimate() and finish(). `labels` holds one SemanticKITTI word per scan
  /// point unless `kind` is kNone. Never throws on bad input: the status of `out` says what
  /// happened. Reuses `out`.
  void process(const Scan& scan, std::span<const std::uint32_t> labels, preprocess::LabelKind kind,
               OdometryOutput& out);

  /// Filter 1, features and registration: everything the scan's pose needs (`out` but for
  /// out.features). Call finish() before the next scan.
  void estimate(const Scan& scan, std::span<const std::uint32_t> labels, preprocess::LabelKind kind,
                OdometryOutput& out);
  /// What the pose does not wait for (so that a real-time caller publishes first): the scan's
  /// less-flat planes, then its features re-projected to its end into out.features (mapping's
  /// input) and indexed as the next scan's reference (not for a held scan).
  void finish(OdometryOutput& out);
  /// Before the first scan: runs `scan` through every stage, registers it against itself, and
  /// then starts afresh (FrameToFrame::restart), so that filter 1's, the features', the k-d
  /// trees' and the solver's buffers have grown to its size and a real-time caller's first
  /// poses do not wait for that. The poses that follow and the counters are as without it.
  void warm_up(const Scan& scan, std::span<const std::uint32_t> labels, preprocess::LabelKind kind);

  /// The features of the last processed scan, before deskew (for inspection and benchmarks;
  /// its planes only once finish() has run).
  const features::FeatureSet& raw_features() const { return features_; }
  /// Totals of the status bits since construction.
  const OdometryCounters& counters() const { return counters_; }

 private:
  LidarOdometryConfig config_;
  std::unique_ptr<parallel::HelperThread> helper_;  // threads >= 2; before the stages that use it
  preprocess::Filter filter_;
  features::FeatureExtractor extractor_;
  FrameToFrame frame_to_frame_;
  std::vector<preprocess::LabelledPoint> kept_;
  features::FeatureSet features_;
  bool registered_ = false;  // estimate() registered features_: finish() makes them the reference
  bool planes_pending_ = false;  // features_ still lacks its planes: finish() adds them
  OdometryCounters counters_;
};

}  // namespace saloam::odometry
