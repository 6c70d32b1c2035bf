#include "daemon/app/label_stage.hpp"

#include <chrono>
#include <exception>

#include "daemon/app/thread_cpu.hpp"

namespace saloam::app {

LabelStage::LabelStage(ScanQueue& scans, SpareBuffers& spares, ArrivingPoints& arriving, Doorbell& own_bell,
                       const StageControl& upstream, ScanLabeller& labeller, pipeline::Pipeline& pipeline,
                       logging::EventQueue& events, StageControl& control)
    : scans_(scans),
      spares_(&spares),
      arriving_(&arriving),
      own_bell_(&own_bell),
      upstream_(&upstream),
      labeller_(&labeller),
      pipeline_(&pipeline),
      events_(&events),
      control_(&control) {
  last_source_.store(static_cast<std::uint8_t>(labeller.source()), std::memory_order_relaxed);
}

void LabelStage::start() {
  thread_.start([this](std::stop_token stop) { run(stop); });
}

LabelSource LabelStage::label_source_of(std::uint64_t scan_sequence) const {
  return static_cast<LabelSource>(sources_[scan_sequence % kSourceHistory].load(std::memory_order_relaxed));
}

void LabelStage::label_arrived() {
  if (!arriving_->take(arrived_)) return;
  const auto start = std::chrono::steady_clock::now();
  try {
    labeller_->label_arrived(arrived_);
  } catch (const std::exception& e) {
    // label() of this scan labels it again from its start; counted and logged there if it fails too.
    events_->push(logging::EventCode::kLabelError, static_cast<std::int64_t>(arrived_.sequence), 0, e.what());
  }
  arrived_label_time_.record_ns(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start).count());
}

void LabelStage::run(std::stop_token stop) {
  name_this_thread("saloam-labels");
  pipeline::ScanInput input;
  while (!stop.stop_requested()) {
    control_->beat(stop, *events_);
    const bool upstream_done = upstream_->finished();
    // A whole scan first: its pose waits. The parts of the next one can wait until then.
    if (!scans_.try_pop(input.scan)) {
      if (!arriving_->empty_approx()) {
        label_arrived();
        continue;
      }
      if (upstream_done) break;
      own_bell_->wait(std::chrono::milliseconds(20),
                      [this] { return !scans_.empty_approx() || !arriving_->empty_approx(); });
      continue;
    }
    LabelSource source = LabelSource::kNone;
    const auto label_start = std::chrono::steady_clock::now();
    try {
      source = labeller_->label(input.scan, input.labels, input.label_kind);
    } catch (const std::exception& e) {
      input.labels.clear();
      input.label_kind = preprocess::LabelKind::kNone;
      label_failures_.store(label_failures_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      events_->push(logging::EventCode::kLabelError, static_cast<std::int64_t>(input.scan.sequence), 0, e.what());
    }
    label_time_.record_ns(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - label_start).count());
    sources_[input.scan.sequence % kSourceHistory].store(static_cast<std::uint8_t>(source), std::memory_order_relaxed);
    last_source_.store(static_cast<std::uint8_t>(source), std::memory_order_relaxed);
    // Lockstep: push waits while odometry is busy. Real time: a full queue refuses the scan.
    if (!pipeline_->push(input)) {
      const std::uint64_t refused = pipeline_refused_.load(std::memory_order_relaxed) + 1;
      pipeline_refused_.store(refused, std::memory_order_relaxed);
      events_->push(logging::EventCode::kPipelineFull, static_cast<std::int64_t>(refused));
    }
    // push() handed back an older scan's buffer (or left this one, when refused): to the
    // decoder for refilling. A full ring drops it here instead, which costs only the reuse.
    if (input.scan.points.capacity() > 0) spares_->try_push(std::move(input.scan.points));
  }
  // The only producer ends (the end of a replay, or stop): the pipeline drains and its results
  // end, so that the publisher's final pop() returns however this loop ended.
  pipeline_->finish();
  control_->set_finished();
}

}  // namespace saloam::app
