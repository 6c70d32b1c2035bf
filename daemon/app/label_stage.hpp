#pragma once
// The labeller thread: scans from the decoder -> labels -> the pipeline. A scan whose labels
// cannot be had goes on unlabelled (geometric features), counted and logged. Remembers which
// label source each scan used, for its pose (by scan sequence).

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>

#include "daemon/app/decoder_stage.hpp"
#include "core/pipeline/pipeline.hpp"
#include "daemon/app/scan_labeller.hpp"
#include "daemon/status/latency_histogram.hpp"

namespace saloam::app {

class LabelStage {
 public:
  /// `spares`: where the point buffers the pipeline hands back go, for the decoder to refill.
  /// `arriving`: the points of the scan being assembled, for the labeller's parts that have
  /// arrived (taken whenever no whole scan waits).
  LabelStage(ScanQueue& scans, SpareBuffers& spares, ArrivingPoints& arriving, Doorbell& own_bell,
             const StageControl& upstream, ScanLabeller& labeller, pipeline::Pipeline& pipeline,
             logging::EventQueue& events, StageControl& control);

  void start();
  void stop() { thread_.stop(); }

  std::uint64_t label_failures() const { return label_failures_.load(std::memory_order_relaxed); }
  /// The label source of the scan with this sequence (recent scans only).
  LabelSource label_source_of(std::uint64_t scan_sequence) const;
  LabelSource last_label_source() const { return static_cast<LabelSource>(last_source_.load(std::memory_order_relaxed)); }
  /// Wall time of each scan's labelling (the labeller, or reading the sidecar): the part of the
  /// pose's latency before odometry.
  const status::LatencyHistogram& label_time() const { return label_time_; }
  /// Wall time of each hand-over's labelling while its scan arrives (off the pose's path).
  const status::LatencyHistogram& arrived_label_time() const { return arrived_label_time_; }

 private:
  void run(std::stop_token stop);
  void label_arrived();
  ScanQueue& scans_;
  SpareBuffers* spares_;
  ArrivingPoints* arriving_;
  Scan arrived_;  // the scan being assembled, so far
  Doorbell* own_bell_;
  const StageControl* upstream_;
  ScanLabeller* labeller_;
  pipeline::Pipeline* pipeline_;
  logging::EventQueue* events_;
  StageControl* control_;
  std::atomic<std::uint64_t> label_failures_{0};
  std::atomic<std::uint64_t> pipeline_refused_{0};
  static constexpr std::size_t kSourceHistory = 256;
  std::array<std::atomic<std::uint8_t>, kSourceHistory> sources_{};
  std::atomic<std::uint8_t> last_source_{0};
  status::LatencyHistogram label_time_;
  status::LatencyHistogram arrived_label_time_;
  StageThread thread_;  // last: stopped before the members its loop uses are destroyed
};

}  // namespace saloam::app
