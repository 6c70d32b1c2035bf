#pragma once
// Every packet is counted once, by the stage that accepts or rejects it.

#include <atomic>
#include <cstdint>
#include <string>
#include <string_view>

#include "drivers/velodyne/model.hpp"

namespace saloam::velodyne {

/// Counters shared by the source thread and the decoder thread. Each counter has one writer;
/// readers (status, tools) load them relaxed.
struct PacketCounters {
  std::atomic<std::uint64_t> received{0};      ///< datagrams/frames seen by the source
  std::atomic<std::uint64_t> accepted{0};      ///< decoded into firings
  std::atomic<std::uint64_t> wrong_size{0};    ///< payload size != 1206
  std::atomic<std::uint64_t> bad_bank_id{0};   ///< a block without 0xEEFF / 0xDDFF
  std::atomic<std::uint64_t> bad_azimuth{0};   ///< a block azimuth > 36000 (0.01 deg; 36000 itself is read as 0)
  std::atomic<std::uint64_t> foreign_source{0};  ///< wrong sender address or port
  std::atomic<std::uint64_t> not_udp{0};       ///< pcap frames that are not IPv4/UDP data packets
  std::atomic<std::uint64_t> time_jump{0};     ///< device time went backwards or jumped
  std::atomic<std::uint64_t> ring_full{0};     ///< dropped because the next stage was full
  std::atomic<std::uint64_t> kernel_drops{0};  ///< UDP datagrams the kernel dropped (full buffer), not in received

  static void bump(std::atomic<std::uint64_t>& counter) { counter.fetch_add(1, std::memory_order_relaxed); }
};

/// Data packets arrived and none decoded: most likely another sensor than the one configured
/// (an HDL-32E or VLP-16 read as an HDL-64E has other bank ids, or the reverse).
bool none_decoded(const PacketCounters& counters);
/// When none_decoded(): "none decoded as MODEL: is OPTION the sensor's?", naming the option that
/// sets the model ("sensor.model", "--model"); else empty.
std::string wrong_model_hint(const PacketCounters& counters, Model model, std::string_view option);

}  // namespace saloam::velodyne
