#pragma once
// The receiver thread: a PacketSource (live UDP or pcap replay) into the packet ring.
//
// Real time (live, or a paced replay): a full ring drops per its policy (counted in
// PacketCounters::ring_full); the source is never held up. Lossless (a replay at `max`):
// the receiver waits for room instead, so a replay is decoded completely and deterministically.
// Replays are restamped: a packet's host stamp becomes the time the source delivered it
// (CLOCK_REALTIME), as if it had just arrived from the sensor, so that the stall timeout,
// sensor presence and the latency all run on the same clock as a live sensor.

#include <atomic>
#include <chrono>
#include <optional>
#include <string>
#include <thread>

#include "core/ring/spsc_ring.hpp"
#include "daemon/app/doorbell.hpp"
#include "daemon/app/stage_control.hpp"
#include "daemon/logging/event_queue.hpp"
#include "drivers/source/packet_source.hpp"
#include "drivers/source/udp_source.hpp"
#include "drivers/velodyne/packet_counters.hpp"

namespace saloam::app {

using PacketRing = ring::SpscRing<velodyne::RawPacket>;

struct ReceiverConfig {
  std::chrono::milliseconds read_timeout{50};  ///< longest source wait (heartbeat, stop)
  bool lossless = false;                       ///< wait for room in the ring instead of dropping
  bool restamp = false;                        ///< host stamp := delivery time (replays)
};

class Receiver {
 public:
  /// Everything passed must outlive the receiver. `udp` (optional) is the same object as
  /// `source` when live: its kernel drop count is published for the status.
  Receiver(source::PacketSource& source, const source::UdpSource* udp, PacketRing& ring,
           velodyne::PacketCounters& counters, Doorbell& consumer, logging::EventQueue& events, StageControl& control,
           ReceiverConfig config);

  void start();
  void stop() { thread_.stop(); }  ///< returns within about read_timeout

  /// Set before finished: the source's error message, if it failed.
  std::optional<std::string> error() const;
  std::uint64_t kernel_drops() const { return kernel_drops_.load(std::memory_order_relaxed); }

 private:
  void run(std::stop_token stop);
  bool push_lossless(std::stop_token stop, const velodyne::RawPacket& packet);

  source::PacketSource* source_;
  const source::UdpSource* udp_;
  PacketRing* ring_;
  velodyne::PacketCounters* counters_;
  Doorbell* consumer_;
  logging::EventQueue* events_;
  StageControl* control_;
  ReceiverConfig config_;
  std::string error_;
  std::atomic<bool> failed_{false};
  std::atomic<std::uint64_t> kernel_drops_{0};
  StageThread thread_;  // last: stopped before the members its loop uses are destroyed
};

}  // namespace saloam::app
