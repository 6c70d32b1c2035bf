#include "daemon/app/receiver.hpp"

#include <exception>

#include "core/parallel/background.hpp"
#include "daemon/app/clock.hpp"
#include "daemon/app/thread_cpu.hpp"

namespace saloam::app {

Receiver::Receiver(source::PacketSource& source, const source::UdpSource* udp, PacketRing& ring,
                   velodyne::PacketCounters& counters, Doorbell& consumer, logging::EventQueue& events,
                   StageControl& control, ReceiverConfig config)
    : source_(&source),
      udp_(udp),
      ring_(&ring),
      counters_(&counters),
      consumer_(&consumer),
      events_(&events),
      control_(&control),
      config_(config) {}

void Receiver::start() {
  thread_.start([this](std::stop_token stop) { run(stop); });
}

std::optional<std::string> Receiver::error() const {
  if (!failed_.load(std::memory_order_acquire)) return std::nullopt;
  return error_;
}

bool Receiver::push_lossless(std::stop_token stop, const velodyne::RawPacket& packet) {
  while (!ring_->try_push_if_room(packet)) {
    if (stop.stop_requested()) return false;
    control_->beat(stop, *events_);  // waiting for the decoder is not a stall of this loop
    consumer_->ring();
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return true;
}

void Receiver::run(std::stop_token stop) {
  name_this_thread("saloam-recv");
  parallel::enter_background();
  velodyne::RawPacket packet;
  std::uint64_t delivered = 0;
  try {
    while (!stop.stop_requested()) {
      control_->beat(stop, *events_);
      const source::ReadResult result = source_->read(packet, config_.read_timeout);
      if (udp_ != nullptr) kernel_drops_.store(udp_->stats().kernel_drops, std::memory_order_relaxed);
      if (result == source::ReadResult::kEnd) {
        const std::string cut_short = source_->cut_short();
        if (cut_short.empty()) {
          events_->push(logging::EventCode::kSourceEnded, static_cast<std::int64_t>(delivered));
        } else {
          events_->push(logging::EventCode::kSourceCutShort, static_cast<std::int64_t>(delivered), 0, cut_short);
        }
        break;
      }
      if (result != source::ReadResult::kPacket) continue;
      ++delivered;
      if (config_.restamp) packet.host_stamp_ns = realtime_ns();
      if (config_.lossless) {
        if (!push_lossless(stop, packet)) break;
      } else if (ring_->try_push(packet) != ring::PushResult::kStored) {
        // Either policy loses exactly one packet: the new one or the oldest queued.
        velodyne::PacketCounters::bump(counters_->ring_full);
      }
      consumer_->ring();
    }
  } catch (const std::exception& e) {
    error_ = e.what();
    failed_.store(true, std::memory_order_release);
    events_->push(logging::EventCode::kSourceError, 0, 0, e.what());
  }
  control_->set_finished();
  consumer_->ring();
}

}  // namespace saloam::app
