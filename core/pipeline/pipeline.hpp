#pragma once
// The whole method on a stream of scans (METHOD.md section 0):
//
//   labels -> filter 1 -> features -> odometry     (odometry thread, at scan rate)
//          -> mapping: frame-to-map, filter 2      (mapping thread, fed through a bounded queue)
//          -> pose = newest correction * newest odometry, once per scan
//
// Interface for the daemon and the offline runner: push a scan with its labels (or without, and
// the pipeline's label source, e.g. the rule-based labeller, labels it on the odometry thread),
// pop one result per scan (the published pose and odometry's report), and optionally mapping's
// per-scan report.
//
// Modes:
//  - kLockstep (replays, tests, saloam-run): nothing is dropped; the pose of scan k is published
//    once mapping has finished scan k-1, with that correction. Odometry of scan k still runs while
//    scan k-1 is being mapped. Same input and config, same poses, bit for bit.
//  - kRealTime (the daemon): nobody waits. When mapping lags, its queue drops the oldest scan
//    (the newest is the most useful for the correction) and the poses published meanwhile carry
//    kPoseMappingLagging; poses use whatever correction is newest when odometry finishes a scan.
//    Deterministic only while mapping keeps up within a scan period (which correction a pose
//    uses then depends on timing).

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "core/map/map_export.hpp"
#include "core/mapping/frame_to_map.hpp"
#include "core/odometry/lidar_odometry.hpp"
#include "core/pipeline/channel.hpp"
#include "core/pipeline/latest_value.hpp"
#include "core/pipeline/pose_composer.hpp"
#include "core/pose/pose_estimate.hpp"
#include "core/scan/scan.hpp"
#include "core/semantic/label_source.hpp"

namespace saloam::pipeline {

enum class PipelineMode : std::uint8_t { kLockstep, kRealTime };

struct PipelineConfig {
  odometry::LidarOdometryConfig odometry;  ///< filter 1, features (semantic / geometric), odometry
  mapping::MappingConfig mapping;          ///< frame-to-map and the second dynamic filter
  bool mapping_enabled = true;             ///< off: poses are odometry only
  PipelineMode mode = PipelineMode::kLockstep;
  std::size_t input_capacity = 4;          ///< scans waiting for odometry (power of two)
  std::size_t mapping_capacity = 2;        ///< scans waiting for mapping (power of two)
  /// Results waiting for the consumer (power of two; lockstep: > 2 * input_capacity + 2, so that a
  /// consumer that pops after each push never makes odometry wait).
  std::size_t result_capacity = 64;
  PoseComposerConfig pose;
};

/// One scan for the pipeline.
struct ScanInput {
  Scan scan;
  /// One SemanticKITTI word per point; or empty (kind kNone): the pipeline's label source, if
  /// it has one, labels the scan.
  std::vector<std::uint32_t> labels;
  preprocess::LabelKind label_kind = preprocess::LabelKind::kNone;
  /// Ground truth per point, for evaluation only (ghost counts); may be empty.
  std::vector<std::uint32_t> truth_labels;
  /// Pipeline::warm_up()'s scan: odometry grows its buffers on it and publishes nothing.
  bool warm_up = false;
  /// label_scan()'s report, when the scan was labelled before the push: its time, and whether
  /// the source failed (the scan then goes on unlabelled). Carried into the ScanResult.
  double labels_ms = 0.0;
  bool label_failed = false;
};

/// Labels `input.scan` with `source` (`scratch`: its reusable buffers): fills labels, label_kind,
/// labels_ms and label_failed. A scan the source cannot label goes on unlabelled (the geometric
/// gates of filter 1 still apply) rather than stopping the pipeline. The pipeline calls it on the
/// odometry thread for scans pushed without labels; a caller may call it before push() instead,
/// on a thread of its own, so that labelling overlaps odometry of the scan before.
void label_scan(semantic::LabelSource& source, semantic::ScanLabels& scratch, ScanInput& input);

/// What the pipeline publishes for each scan.
struct ScanResult {
  std::uint64_t index = 0;     ///< pipeline index: 0, 1, 2, ... in push order
  PoseEstimate pose;           ///< the published pose
  bool labelled = false;       ///< the scan had labels (pushed, or from the label source)
  bool label_failed = false;   ///< the label source threw: the scan went on without labels
  bool correction_valid = false;
  std::uint64_t correction_index = 0;  ///< the mapped scan whose correction the pose uses
  // Odometry's report on this scan.
  std::uint32_t odometry_status = 0;   ///< odometry::OdometryStatus bits
  double labels_ms = 0.0;              ///< label_scan()'s time, here or before the push (0 if labels came with the scan)
  odometry::StageTimings odometry_timings;
  odometry::CorrespondenceCounts odometry_correspondences;
  std::uint32_t odometry_rounds = 0;   ///< association + solve rounds (odometry::OdometryOutput::solve_rounds)
  preprocess::FilterCounters filter;
  std::uint32_t edges = 0;             ///< less-sharp edges handed to mapping
  std::uint32_t planes = 0;            ///< less-flat planes handed to mapping (0 in real time: made after the pose)
};

struct PipelineStats {
  std::uint64_t pushed = 0;           ///< scans accepted by push()
  std::uint64_t input_dropped = 0;    ///< scans refused by push(): the input queue was full (real time)
  std::uint64_t odometry_done = 0;    ///< scans through odometry
  std::uint64_t label_failures = 0;   ///< scans the label source could not label (went on unlabelled)
  std::uint64_t mapping_dropped = 0;  ///< scans mapping never saw: its queue was full (real time)
  std::uint64_t mapped = 0;           ///< scans through mapping
  std::uint64_t results_dropped = 0;  ///< results the consumer did not pop in time (real time)
  std::uint64_t stop_discarded = 0;          ///< queued scans odometry skipped after stop()
  std::uint64_t stop_discarded_mapping = 0;  ///< queued scans mapping skipped after stop()
  /// CPU time each thread used so far, s (CLOCK_THREAD_CPUTIME_ID, read after every scan): the
  /// throughput bound on free cores, which wall times on a shared machine do not show.
  double odometry_cpu_s = 0.0;
  double mapping_cpu_s = 0.0;
};

class Pipeline {
 public:
  /// `labels` labels the scans pushed without labels (owned; called on the odometry thread).
  /// `result_ready`, if set, is called on the thread that queued a result, right after it did,
  /// and once more when the results end: a consumer's wake-up, which must not block.
  explicit Pipeline(PipelineConfig config = {}, std::unique_ptr<semantic::LabelSource> labels = nullptr,
                    std::function<void()> result_ready = {});
  ~Pipeline();  ///< finishes (drains) and joins the threads
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  const PipelineConfig& config() const { return config_; }

  /// Producer thread: hands a scan over; `input` receives an old buffer back. Lockstep: waits
  /// while the input queue is full and returns true. Real time: never waits; false (and the scan
  /// is counted in input_dropped) when the queue is full.
  bool push(ScanInput& input);
  /// Before the first scan (real time): hands over a scan as large as the largest to come
  /// (with its labels, if the scans will have some) on which odometry grows its buffers, so
  /// that the first scans' poses do not wait for that. Neither counted nor published; the
  /// poses do not change.
  void warm_up(ScanInput& input);
  /// No more scans: the threads drain their queues and stop.
  void finish();
  /// No more scans, and soon (the daemon's SIGTERM): each thread finishes the scan it holds and
  /// skips what is still queued (counted in stop_discarded*), so that a loaded machine stops
  /// within a scan's time rather than after every queued one. Then as finish().
  void stop();

  /// Consumer thread: the next result, without waiting; false if none is ready. Lockstep: the
  /// odometry thread waits while the result queue is full, so pop results after each push.
  bool try_pop(ScanResult& out);
  /// Any thread: a result is queued (try_pop() will find it), or the results have ended.
  bool result_waiting() const { return results_.size_approx() > 0 || results_.closed(); }
  /// Waits for the next result; false once finish() was called and every result was delivered.
  bool pop(ScanResult& out);
  /// Mapping's per-scan report, a second queue that never makes mapping wait: when the
  /// consumer does not keep up with it, the oldest reports are dropped (poses are unaffected).
  bool try_pop_mapping(mapping::MappingOutput& out);
  /// Waits for the next report; false once mapping has stopped and every report was delivered.
  bool pop_mapping(mapping::MappingOutput& out);
  /// Finishes, discards undelivered results and reports, and joins the threads.
  void join();

  PipelineStats stats() const;

  /// The map, once join() has returned (the threads are stopped).
  const mapping::FrameToMap& mapping() const { return mapping_; }

  /// Any thread, while running (the daemon's SIGUSR1): asks the mapping thread for a copy of
  /// the map, taken between two scans (at once when mapping is idle). Never waits.
  void request_map_snapshot();
  /// The copy once taken (then cleared); nullopt before. Never waits on the mapping thread
  /// for longer than it takes to move a vector.
  std::optional<std::vector<map::ExportedPoint>> take_map_snapshot();

 private:
  void odometry_loop();
  void mapping_loop();
  // The two halves of the method on one scan.
  void odometry_step(ScanInput& input, std::uint64_t index, mapping::MappingInput& to_mapping, ScanResult& result);
  void label(ScanInput& input, ScanResult& result);
  void describe(std::uint64_t index, const mapping::MappingInput& scan, ScanResult& result);
  void compose(const mapping::MappingInput& scan, bool mapping_dropped, ScanResult& result);
  bool hand_over_dropping(mapping::MappingInput& scan);
  /// Queues a result for the consumer (lockstep: waits for room) and rings its wake-up.
  void deliver(ScanResult& result);
  /// No more results: closes their queue and rings the wake-up.
  void end_results();
  void mapping_step(const mapping::MappingInput& input, mapping::MappingOutput& out);

  PipelineConfig config_;
  std::unique_ptr<semantic::LabelSource> labels_;
  std::function<void()> result_ready_;
  semantic::ScanLabels scan_labels_;
  odometry::LidarOdometry odometry_;
  mapping::FrameToMap mapping_;
  PoseComposer composer_;
  Correction correction_seen_;              // the thread that composes: the newest correction it read
  std::uint64_t mapping_drops_seen_ = 0;    // odometry thread: mapping queue drops so far

  Channel<ScanInput> input_;
  Channel<mapping::MappingInput> to_mapping_;
  Channel<ScanResult> pending_results_;  // lockstep: odometry's reports, for mapping to compose
  Channel<ScanResult> results_;
  Channel<mapping::MappingOutput> mapping_reports_;
  LatestValue<Correction> correction_;
  std::atomic<std::uint64_t> mapped_{0};  // scans mapping has finished
  std::atomic<std::uint64_t> pushed_{0};
  std::atomic<std::uint64_t> input_dropped_{0};
  std::atomic<std::uint64_t> odometry_done_{0};
  std::atomic<std::uint64_t> label_failures_{0};
  std::atomic<double> odometry_cpu_s_{0.0};
  std::atomic<double> mapping_cpu_s_{0.0};
  std::atomic<bool> finished_{false};
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> stop_discarded_{0};
  std::atomic<std::uint64_t> stop_discarded_mapping_{0};
  std::atomic<bool> snapshot_requested_{false};
  std::mutex snapshot_mutex_;  // guards snapshot_ (held only to move it in or out)
  std::optional<std::vector<map::ExportedPoint>> snapshot_;
  bool joined_ = false;
  std::thread odometry_thread_;
  std::thread mapping_thread_;
};

}  // namespace saloam::pipeline
