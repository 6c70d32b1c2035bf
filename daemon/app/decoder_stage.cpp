#include "daemon/app/decoder_stage.hpp"

#include <chrono>

#include "core/parallel/background.hpp"
#include "daemon/app/clock.hpp"
#include "daemon/app/thread_cpu.hpp"

namespace saloam::app {
namespace {
constexpr std::size_t kPacketsPerIteration = 64;  // then poll, beat and check stop
constexpr std::chrono::milliseconds kIdleWait{20};
}  // namespace

DecoderStage::DecoderStage(PacketRing& packets, Doorbell& own_bell, const StageControl& upstream,
                           velodyne::Decoder& decoder, velodyne::PacketCounters& counters, ScanQueue& scans,
                           SpareBuffers& spares, ArrivingPoints& arriving, Doorbell& consumer,
                           logging::EventQueue& events, StageControl& control, DecoderStageConfig config)
    : packets_(&packets),
      own_bell_(&own_bell),
      upstream_(&upstream),
      decoder_(&decoder),
      counters_(&counters),
      scans_(&scans),
      spares_(&spares),
      arriving_(&arriving),
      consumer_(&consumer),
      events_(&events),
      control_(&control),
      config_(config),
      assembler_(std::make_unique<velodyne::ScanAssembler>(config.assembler, [this](Scan&& scan) { emit(std::move(scan)); })) {}

void DecoderStage::start() {
  thread_.start([this](std::stop_token stop) { run(stop); });
}

void DecoderStage::emit(Scan&& scan) {
  const std::uint64_t n = scans_emitted_.load(std::memory_order_relaxed);
  if (n == 0) {
    events_->push(logging::EventCode::kFirstScan, static_cast<std::int64_t>(scan.sequence),
                  static_cast<std::int64_t>(scan.points.size()));
  }
  if (scan.close_reason == ScanCloseReason::kStall) {
    events_->push(logging::EventCode::kScanClosedByStall, static_cast<std::int64_t>(scan.sequence), scan.packet_count);
  } else if (scan.close_reason == ScanCloseReason::kTimeJump) {
    events_->push(logging::EventCode::kTimeJump,
                  static_cast<std::int64_t>(counters_->time_jump.load(std::memory_order_relaxed)));
  }
  if (config_.lossless) {
    while (!scans_->try_push_if_room(std::move(scan))) {
      if (stop_.stop_requested()) return;
      control_->beat(stop_, *events_);
      consumer_->ring();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  } else if (scans_->try_push(std::move(scan)) == ring::PushResult::kRefused) {
    const std::uint64_t dropped = scans_dropped_.load(std::memory_order_relaxed) + 1;
    scans_dropped_.store(dropped, std::memory_order_relaxed);
    events_->push(logging::EventCode::kScanQueueFull, static_cast<std::int64_t>(dropped));
  }
  scans_emitted_.store(n + 1, std::memory_order_relaxed);
  consumer_->ring();
}

void DecoderStage::run(std::stop_token stop) {
  name_this_thread("saloam-decode");
  parallel::enter_background();
  stop_ = stop;
  velodyne::RawPacket packet;
  auto decoded = std::make_unique<velodyne::DecodedPacket>();  // 30 kB: not on the stack
  while (!stop.stop_requested()) {
    control_->beat(stop, *events_);
    // Read the flag before draining: everything pushed before it was set is then in the ring.
    const bool upstream_done = upstream_->finished();
    // One spare at a time: the others wait in the ring (a second one handed over would be freed).
    if (!assembler_->has_spare() && spares_->try_pop(spare_)) assembler_->recycle(std::move(spare_));
    std::size_t n = 0;
    while (n < kPacketsPerIteration && packets_->try_pop(packet)) {
      ++n;
      if (decoder_->decode(packet, *decoded, *counters_) == velodyne::PacketStatus::kAccepted) {
        assembler_->push(*decoded, *counters_);
        const Scan* open = assembler_->open_scan();
        if (open != nullptr && arriving_->after_packet(*open)) consumer_->ring();
      }
    }
    if (n > 0) continue;
    if (upstream_done) {
      assembler_->finish();
      break;
    }
    if (config_.poll_stalls) assembler_->poll(realtime_ns());
    if (assembler_->partial_scans_dropped() != partial_reported_) {
      partial_reported_ = assembler_->partial_scans_dropped();
      events_->push(logging::EventCode::kPartialScanDropped, static_cast<std::int64_t>(partial_reported_));
    }
    own_bell_->wait(kIdleWait, [this] { return !packets_->empty_approx(); });
  }
  control_->set_finished();
  consumer_->ring();
}

}  // namespace saloam::app
