#include "core/pipeline/pipeline.hpp"

#include <pthread.h>

#include <chrono>
#include <ctime>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/parallel/background.hpp"

namespace saloam::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

double elapsed_ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

// A name for top and /proc/<pid>/task/*/comm (at most 15 characters), so that saloamd's
// per-thread CPU report tells odometry from mapping.
void name_this_thread(const char* name) { pthread_setname_np(pthread_self(), name); }

double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

ring::FullPolicy policy_for(PipelineMode mode) {
  // Lockstep never drops (the producer waits); real time keeps the freshest data.
  return mode == PipelineMode::kLockstep ? ring::FullPolicy::kDropNewest : ring::FullPolicy::kDropOldest;
}

const PipelineConfig& checked(const PipelineConfig& config) {
  if (config.mode == PipelineMode::kLockstep && config.result_capacity <= 2 * config.input_capacity + 2) {
    throw std::invalid_argument("PipelineConfig: result_capacity " + std::to_string(config.result_capacity) +
                                " must exceed 2 * input_capacity + 2 in lockstep mode");
  }
  return config;
}

Correction correction_of(const mapping::MappingOutput& out) {
  Correction c;
  c.valid = true;
  c.index = out.index;
  c.solved = out.solved;
  c.T_world_odom = out.T_world_odom;
  c.degenerate_axes = out.degeneracy.axes;
  c.information = out.information;
  return c;
}

}  // namespace

Pipeline::Pipeline(PipelineConfig config, std::unique_ptr<semantic::LabelSource> labels,
                   std::function<void()> result_ready)
    : config_(checked(config)),
      labels_(std::move(labels)),
      result_ready_(std::move(result_ready)),
      odometry_(config.odometry),
      mapping_(config.mapping),
      composer_(config.pose),
      input_(config.input_capacity, policy_for(config.mode)),
      to_mapping_(config.mapping_capacity, policy_for(config.mode)),
      pending_results_(2 * config.mapping_capacity, policy_for(config.mode)),  // a power of two, > mapping_capacity
      results_(config.result_capacity, policy_for(config.mode)),
      mapping_reports_(2 * config.result_capacity, ring::FullPolicy::kDropOldest) {
  mapping_thread_ = std::thread([this] {
    name_this_thread("saloam-mapping");
    parallel::enter_background();  // the pose waits for odometry only
    mapping_loop();
  });
  odometry_thread_ = std::thread([this] {
    name_this_thread("saloam-odometry");
    odometry_loop();
  });
}

Pipeline::~Pipeline() { join(); }

bool Pipeline::push(ScanInput& input) {
  if (config_.mode == PipelineMode::kLockstep) {
    input_.push_wait(input);
  } else {
    const ring::PushResult result = input_.try_push(input);
    if (result == ring::PushResult::kRefused) {
      input_dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    if (result == ring::PushResult::kStoredDroppedOldest) input_dropped_.fetch_add(1, std::memory_order_relaxed);
  }
  pushed_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

void Pipeline::warm_up(ScanInput& input) {
  input.warm_up = true;
  input_.push_wait(input);  // the queue is empty before the first scan
}

void Pipeline::finish() {
  if (!finished_.exchange(true)) input_.close();
}

void Pipeline::stop() {
  stopping_.store(true, std::memory_order_release);
  finish();
}

bool Pipeline::try_pop(ScanResult& out) { return results_.try_pop(out); }
bool Pipeline::pop(ScanResult& out) { return results_.pop_wait(out); }
bool Pipeline::try_pop_mapping(mapping::MappingOutput& out) { return mapping_reports_.try_pop(out); }
bool Pipeline::pop_mapping(mapping::MappingOutput& out) { return mapping_reports_.pop_wait(out); }

void Pipeline::join() {
  if (joined_) return;
  finish();
  ScanResult discarded;
  while (results_.pop_wait(discarded)) {
  }
  odometry_thread_.join();
  mapping_thread_.join();
  joined_ = true;
}

PipelineStats Pipeline::stats() const {
  PipelineStats s;
  s.pushed = pushed_.load(std::memory_order_relaxed);
  s.input_dropped = input_dropped_.load(std::memory_order_relaxed);
  s.odometry_done = odometry_done_.load(std::memory_order_relaxed);
  s.label_failures = label_failures_.load(std::memory_order_relaxed);
  s.odometry_cpu_s = odometry_cpu_s_.load(std::memory_order_relaxed);
  s.mapping_cpu_s = mapping_cpu_s_.load(std::memory_order_relaxed);
  const ring::RingCounters to_mapping = to_mapping_.counters();
  s.mapping_dropped = to_mapping.dropped_oldest + to_mapping.dropped_newest;
  s.mapped = mapped_.load(std::memory_order_relaxed);
  s.results_dropped = results_.counters().dropped_oldest;
  s.stop_discarded = stop_discarded_.load(std::memory_order_relaxed);
  s.stop_discarded_mapping = stop_discarded_mapping_.load(std::memory_order_relaxed);
  return s;
}

void label_scan(semantic::LabelSource& source, semantic::ScanLabels& scratch, ScanInput& input) {
  const auto start = Clock::now();
  input.label_failed = false;
  try {
    source.label(input.scan, scratch);
    input.labels.swap(scratch.words);
    input.label_kind =
        scratch.carries_motion ? preprocess::LabelKind::kWithMotion : preprocess::LabelKind::kWithoutMotion;
  } catch (const std::exception&) {
    input.labels.clear();
    input.label_kind = preprocess::LabelKind::kNone;
    input.label_failed = true;
  }
  input.labels_ms = elapsed_ms(start);
}

// Labels of a scan pushed without any, from the label source; or the report of the labelling
// done before the push.
void Pipeline::label(ScanInput& input, ScanResult& result) {
  if (input.label_kind == preprocess::LabelKind::kNone && !input.label_failed && labels_) {
    label_scan(*labels_, scan_labels_, input);
  }
  result.labels_ms = input.labels_ms;
  result.label_failed = input.label_failed;
  if (input.label_failed) label_failures_.fetch_add(1, std::memory_order_relaxed);
  // The buffers go round (push() hands them back): the next scan in them starts unreported.
  input.labels_ms = 0.0;
  input.label_failed = false;
}

// The first half of the method on one scan: labels -> filter 1 -> features -> odometry's pose
// (odometry_.finish(), which the pose does not wait for, comes after). The scan
// and its labels then go on to mapping (what the scan saw, for the second dynamic filter): by
// swapping buffers, which come back to the producer through the input queue.
void Pipeline::odometry_step(ScanInput& input, std::uint64_t index, mapping::MappingInput& to_mapping,
                             ScanResult& result) {
  label(input, result);
  const bool labelled = input.label_kind != preprocess::LabelKind::kNone;
  result.labelled = labelled;
  const std::span<const std::uint32_t> labels = labelled ? std::span<const std::uint32_t>(input.labels)
                                                         : std::span<const std::uint32_t>();
  to_mapping.index = index;
  odometry_.estimate(input.scan, labels, input.label_kind, to_mapping.odometry);
  std::swap(to_mapping.scan, input.scan);
  to_mapping.labels.swap(input.labels);
  if (!labelled) to_mapping.labels.clear();
  to_mapping.truth_labels.swap(input.truth_labels);
  to_mapping.use_firing_times = config_.odometry.odometry.deskew;
  to_mapping.sweep_motion_known =
      !config_.odometry.odometry.deskew ||
      (to_mapping.odometry.status & (odometry::kOdometryFirstScan | odometry::kOdometryPredicted)) == 0;
}

// The second half: frame-to-map, filter 2, insertion; the new correction for the poses.
void Pipeline::mapping_step(const mapping::MappingInput& input, mapping::MappingOutput& out) {
  mapping_.process(input, out);
  correction_.publish(correction_of(out));
}

void Pipeline::odometry_loop() {
  const bool lockstep = config_.mode == PipelineMode::kLockstep;
  ScanInput input;
  mapping::MappingInput to_mapping;
  ScanResult result;
  bool mapping_dropped = false;  // the last hand-over dropped a scan: flags the next pose
  std::uint64_t index = 0;
  while (input_.pop_wait(input)) {
    if (input.warm_up) {
      input.warm_up = false;  // the buffers go round: the next scan in them is a real one
      odometry_.warm_up(input.scan, input.labels, input.label_kind);
      continue;
    }
    if (stopping_.load(std::memory_order_acquire)) {
      stop_discarded_.fetch_add(1, std::memory_order_relaxed);
      ++index;
      continue;  // popped all the same: the producer's buffers come back, nothing waits
    }
    odometry_step(input, index, to_mapping, result);
    if (lockstep) {
      odometry_.finish(to_mapping.odometry);
      describe(index, to_mapping, result);
      if (config_.mapping_enabled) {
        // Replays: the pose uses exactly the correction of scan index - 1, so mapping composes
        // it when it has finished that scan, and odometry goes on with the next scans meanwhile.
        pending_results_.push_wait(result);
        to_mapping_.push_wait(to_mapping);
      } else {
        compose(to_mapping, false, result);
        deliver(result);
      }
    } else {
      // Real time: the pose goes out first; the next scan's reference and mapping's input after.
      describe(index, to_mapping, result);
      compose(to_mapping, mapping_dropped, result);
      deliver(result);
      odometry_.finish(to_mapping.odometry);
      if (config_.mapping_enabled) mapping_dropped = hand_over_dropping(to_mapping);
    }
    odometry_cpu_s_.store(thread_cpu_s(), std::memory_order_relaxed);
    odometry_done_.fetch_add(1, std::memory_order_relaxed);
    ++index;
  }
  pending_results_.close();
  to_mapping_.close();
  if (!(lockstep && config_.mapping_enabled)) end_results();  // else mapping's, once it has drained
}

// Odometry's report on the scan (the odometry thread: it reads the odometry's features).
void Pipeline::describe(std::uint64_t index, const mapping::MappingInput& scan, ScanResult& result) {
  const odometry::OdometryOutput& odometry = scan.odometry;
  const bool held = (odometry.status & odometry::kOdometryHeld) != 0;
  const features::FeatureSet& features = odometry_.raw_features();  // planes: only after finish()
  result.index = index;
  result.odometry_status = odometry.status;
  result.odometry_timings = odometry.timings;
  result.odometry_correspondences = odometry.correspondences;
  result.odometry_rounds = odometry.solve_rounds;
  result.filter = odometry.filter;
  result.edges = held ? 0U : static_cast<std::uint32_t>(features.edges.size());
  result.planes = held ? 0U : static_cast<std::uint32_t>(features.planes.size());
}

// The published pose: the newest correction composed with odometry (in lockstep, on the mapping
// thread before it maps the scan: the correction is then exactly scan index - 1's).
void Pipeline::compose(const mapping::MappingInput& scan, bool mapping_dropped, ScanResult& result) {
  if (config_.mapping_enabled) correction_.read(correction_seen_);
  result.correction_valid = correction_seen_.valid;
  result.correction_index = correction_seen_.index;
  result.pose = composer_.compose(result.index, scan.scan.host_last_packet_ns, scan.odometry, correction_seen_,
                                  config_.mapping_enabled, mapping_dropped);
}

void Pipeline::deliver(ScanResult& result) {
  if (config_.mode == PipelineMode::kLockstep) {
    results_.push_wait(result);
  } else {
    results_.try_push(result);  // a full queue drops its oldest result: the consumer is behind
  }
  if (result_ready_) result_ready_();
}

void Pipeline::end_results() {
  results_.close();
  if (result_ready_) result_ready_();
}

// Real time: hands the scan to mapping without waiting (drop-oldest: never refused); true when
// that dropped a scan mapping had not taken yet.
bool Pipeline::hand_over_dropping(mapping::MappingInput& scan) {
  to_mapping_.try_push(scan);
  const ring::RingCounters counters = to_mapping_.counters();
  const std::uint64_t drops = counters.dropped_oldest + counters.dropped_newest;
  const bool dropped = drops != mapping_drops_seen_;
  mapping_drops_seen_ = drops;
  return dropped;
}

void Pipeline::request_map_snapshot() {
  snapshot_requested_.store(true, std::memory_order_release);
  to_mapping_.wake();
}

std::optional<std::vector<map::ExportedPoint>> Pipeline::take_map_snapshot() {
  const std::lock_guard lock(snapshot_mutex_);
  return std::exchange(snapshot_, std::nullopt);
}

void Pipeline::mapping_loop() {
  // Lockstep with mapping: this thread composes the poses (odometry_loop).
  const bool composes = config_.mode == PipelineMode::kLockstep && config_.mapping_enabled;
  mapping::MappingInput input;
  mapping::MappingOutput out;
  ScanResult result;
  for (;;) {
    const auto waited = to_mapping_.pop_wait_unless(input, snapshot_requested_);
    // The copy is taken here, between two scans, so that it is one consistent map; the copy
    // costs mapping a few milliseconds once per request (real time: its queue absorbs them).
    if (snapshot_requested_.exchange(false, std::memory_order_acq_rel)) {
      std::vector<map::ExportedPoint> points = map::collect_points(mapping_.map());
      const std::lock_guard lock(snapshot_mutex_);
      snapshot_ = std::move(points);
    }
    if (waited == Channel<mapping::MappingInput>::Waited::kClosed) break;
    if (waited == Channel<mapping::MappingInput>::Waited::kInterrupted) continue;
    const bool pending = composes && pending_results_.pop_wait(result);  // pushed before `input`: there
    if (stopping_.load(std::memory_order_acquire)) {
      stop_discarded_mapping_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    if (pending) {
      compose(input, false, result);
      deliver(result);
    }
    mapping_step(input, out);
    mapping_cpu_s_.store(thread_cpu_s(), std::memory_order_relaxed);
    mapped_.fetch_add(1, std::memory_order_relaxed);  // a count for the status; nobody waits on it
    mapping_reports_.try_push(out);
  }
  mapping_reports_.close();
  if (composes) end_results();  // the last result is pushed
}

}  // namespace saloam::pipeline
