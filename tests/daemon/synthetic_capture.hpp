#pragma once
// A small HDL-64E S2 capture for the daemon's tests, made with the project's packet encoder
// and pcap writer: whole revolutions at 600 rpm of a wall whose range varies with azimuth,
// stamped as the sensor would (device time and capture time advance together). Until the
// simulator's drives are used, this is what the daemon replays.

#include <cmath>
#include <filesystem>
#include <vector>

#include "drivers/source/pcap_writer.hpp"
#include "drivers/velodyne/calibration.hpp"
#include "drivers/velodyne/encoder.hpp"

namespace saloam::test {

struct SyntheticCapture {
  std::uint64_t packets = 0;
  double duration_s = 0.0;
};

/// Writes `revolutions` turns (plus the packets before the first cut) to `path`.
inline SyntheticCapture write_synthetic_capture(const std::filesystem::path& path, const velodyne::Calibration& calibration,
                                                double revolutions, std::int64_t start_epoch_ns = 1'700'000'000'000'000'000) {
  using namespace velodyne;
  PacketEncoder encoder(Model::kHdl64eS2, ReturnMode::kStrongest, calibration);
  const FiringSchedule& schedule = encoder.schedule();
  const int per_packet = encoder.firings_per_packet();
  const double period_ns = schedule.firing_period_ns();
  const double cdeg_per_ns = 36000.0 / 100e6;  // 600 rpm
  const auto firings_total = static_cast<std::uint64_t>(revolutions * 100e6 / period_ns);
  source::PcapWriter writer(path);
  std::vector<FiringData> firings(static_cast<std::size_t>(per_packet));
  RawPacket packet;
  SyntheticCapture out;
  const std::uint32_t start_us = 5'000'000;  // 5 s past the hour
  for (std::uint64_t f = 0; f < firings_total; f += static_cast<std::uint64_t>(per_packet)) {
    for (int i = 0; i < per_packet; ++i) {
      const double t_ns = static_cast<double>(f + static_cast<std::uint64_t>(i)) * period_ns;
      const double azimuth = std::fmod(t_ns * cdeg_per_ns, 36000.0);
      FiringData& firing = firings[static_cast<std::size_t>(i)];
      firing.azimuth_cdeg = static_cast<std::uint16_t>(azimuth);
      const double range_m = 15.0 + 5.0 * std::sin(azimuth * M_PI / 18000.0 * 3.0);
      for (auto& block : firing.blocks) {
        for (auto& r : block) r = {static_cast<std::uint16_t>(range_m / 0.002), 80};
      }
    }
    const auto offset_us = static_cast<std::uint32_t>(static_cast<double>(f) * period_ns / 1000.0);
    encoder.encode(firings, start_us + offset_us, packet);
    writer.write_udp(start_epoch_ns + std::int64_t{offset_us} * 1000, {0xC0A801C9, 2368}, {0xFFFFFFFF, 2368},
                     std::span<const std::uint8_t>(packet.payload.data(), packet.size));
    ++out.packets;
    out.duration_s = offset_us * 1e-6;
  }
  writer.close();
  return out;
}

}  // namespace saloam::test
