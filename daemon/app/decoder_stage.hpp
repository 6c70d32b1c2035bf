#pragma once
// The decoder thread: packets from the ring -> Decoder (points) -> ScanAssembler (one scan per
// revolution) -> the scan queue to the labeller. Closes a scan after a stall even without
// packets (poll on every iteration), and at the end of a replay.

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>
#include <thread>

#include "core/ring/spsc_ring.hpp"
#include "core/scan/scan.hpp"
#include "daemon/app/arriving_points.hpp"
#include "daemon/app/doorbell.hpp"
#include "daemon/app/receiver.hpp"
#include "daemon/app/stage_control.hpp"
#include "daemon/logging/event_queue.hpp"
#include "drivers/velodyne/decoder.hpp"
#include "drivers/velodyne/scan_assembler.hpp"

namespace saloam::app {

using ScanQueue = ring::SpscRing<Scan>;
/// Point buffers of scans the pipeline is done with, from the labeller back to the decoder:
/// the assembler fills them again instead of faulting in ~5 MB of fresh pages per scan on the
/// packet path.
using SpareBuffers = ring::SpscRing<std::vector<LidarPoint>>;

struct DecoderStageConfig {
  velodyne::ScanAssemblerConfig assembler;
  bool lossless = false;  ///< wait for room in the scan queue instead of dropping the scan
  /// Close a scan after stall_timeout without packets (host time). Off for lossless replays,
  /// whose capture stamps are not on the host clock (and a waiting replay is not a stall).
  bool poll_stalls = true;
};

class DecoderStage {
 public:
  /// `upstream`: the receiver's control (its finished flag ends this stage once the ring is empty).
  /// `arriving`: where the open scan's points go while it is assembled (see ArrivingPoints).
  DecoderStage(PacketRing& packets, Doorbell& own_bell, const StageControl& upstream, velodyne::Decoder& decoder,
               velodyne::PacketCounters& counters, ScanQueue& scans, SpareBuffers& spares, ArrivingPoints& arriving,
               Doorbell& consumer, logging::EventQueue& events, StageControl& control, DecoderStageConfig config);

  void start();
  void stop() { thread_.stop(); }

  std::uint64_t scans_emitted() const { return scans_emitted_.load(std::memory_order_relaxed); }
  std::uint64_t scans_dropped() const { return scans_dropped_.load(std::memory_order_relaxed); }
  /// Scans assembled into a buffer that came back from the labeller.
  std::uint64_t buffers_reused() const { return spares_->counters().popped; }
  bool first_scan_decoded() const { return scans_emitted() > 0; }

 private:
  void run(std::stop_token stop);
  void emit(Scan&& scan);

  PacketRing* packets_;
  Doorbell* own_bell_;
  const StageControl* upstream_;
  velodyne::Decoder* decoder_;
  velodyne::PacketCounters* counters_;
  ScanQueue* scans_;
  SpareBuffers* spares_;
  ArrivingPoints* arriving_;
  std::vector<LidarPoint> spare_;  // popped from spares_, handed to the assembler
  Doorbell* consumer_;
  logging::EventQueue* events_;
  StageControl* control_;
  DecoderStageConfig config_;
  std::unique_ptr<velodyne::ScanAssembler> assembler_;
  std::stop_token stop_;  // of the running thread, for emit()'s lossless wait
  std::uint64_t partial_reported_ = 0;
  std::atomic<std::uint64_t> scans_emitted_{0};
  std::atomic<std::uint64_t> scans_dropped_{0};
  StageThread thread_;  // last: stopped before the members its loop uses are destroyed
};

}  // namespace saloam::app
