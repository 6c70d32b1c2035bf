// The real HDL-32E and VLP-16 captures through PcapSource -> Decoder -> ScanAssembler: the
// number of scans, points and packets per scan, azimuth coverage, times (data README figures).

#include <gtest/gtest.h>

#include <algorithm>

#include "drivers/source/pcap_source.hpp"
#include "drivers/velodyne/decoder.hpp"
#include "drivers/velodyne/scan_assembler.hpp"
#include "tests/support/test_data.hpp"

namespace saloam::source {
namespace {

struct Decoded {
  std::vector<Scan> scans;
  velodyne::PacketCounters counters;
  int largest_firing_step_cdeg = 0;  // between consecutive firings of consecutive accepted packets
  int firing_steps_after_a_rejected_packet = 0;  // excused: the rejected packet's firings are missing
};

void decode(const std::filesystem::path& pcap, velodyne::Model model, const std::filesystem::path& calib,
            bool partial, float min_range_m, Decoded& out) {
  velodyne::DecoderConfig decoder_config;
  decoder_config.min_range_m = min_range_m;
  velodyne::Decoder decoder(model, velodyne::ReturnMode::kStrongest, velodyne::load_calibration(calib), decoder_config);
  velodyne::ScanAssemblerConfig assembler_config;
  assembler_config.emit_partial_scans = partial;
  velodyne::ScanAssembler assembler(assembler_config, [&](Scan&& scan) { out.scans.push_back(std::move(scan)); });
  PcapSource source({.path = pcap}, out.counters);
  velodyne::RawPacket packet;
  velodyne::DecodedPacket decoded;
  int previous_azimuth = -1;
  bool after_rejected = false;
  while (source.read(packet, std::chrono::milliseconds(100)) == ReadResult::kPacket) {
    if (decoder.decode(packet, decoded, out.counters) != velodyne::PacketStatus::kAccepted) {
      after_rejected = true;
      continue;
    }
    for (std::size_t f = 0; f < decoded.firing_count; ++f) {
      const int azimuth = decoded.firings[f].azimuth_cdeg;
      if (previous_azimuth >= 0) {
        const int step = (azimuth - previous_azimuth + 36000) % 36000;
        if (after_rejected) {
          ++out.firing_steps_after_a_rejected_packet;
        } else {
          out.largest_firing_step_cdeg = std::max(out.largest_firing_step_cdeg, step);
        }
      }
      after_rejected = false;
      previous_azimuth = azimuth;
    }
    assembler.push(decoded, out.counters);
  }
  assembler.finish();
}

// Largest step between neighbouring point azimuths round the circle, 0.01 deg.
int largest_azimuth_gap_cdeg(const Scan& scan) {
  std::vector<int> azimuths;
  for (const LidarPoint& p : scan.points) azimuths.push_back(p.azimuth_cdeg);
  std::sort(azimuths.begin(), azimuths.end());
  azimuths.erase(std::unique(azimuths.begin(), azimuths.end()), azimuths.end());
  if (azimuths.empty()) return 36000;
  int gap = azimuths.front() + 36000 - azimuths.back();
  for (std::size_t i = 1; i < azimuths.size(); ++i) gap = std::max(gap, azimuths[i] - azimuths[i - 1]);
  return gap;
}

struct Expected {
  std::string pcap;
  velodyne::Model model;
  std::string calib;
  std::size_t full_scans;      // revolutions between the first and the last cut
  std::uint32_t min_packets;   // per full scan
  std::uint32_t max_packets;
  std::size_t min_points;      // per full scan, default 0.9 m minimum range
  std::size_t max_points;
  double revolution_ms;        // device-time period of the full scans
  std::uint32_t first_partial_packets;
  std::uint32_t last_partial_packets;
};

const Expected kHdl32e{"pcap_hdl32e_veloview/monterey-first-100-packets.pcap",
                       velodyne::Model::kHdl32e, "calib_ros_velodyne/32db.yaml",
                       17, 154, 156, 49000, 50500, 84.93, 13, 79};
const Expected kVlp16{"pcap_vlp16_veloview/vlp-16-test-90deg-1-50-frames.pcap",
                      velodyne::Model::kVlp16, "calib_ros_velodyne/VLP16db.yaml",
                      49, 38, 40, 11000, 12000, 50.05, 35, 20};

class DecodeReal : public ::testing::TestWithParam<Expected> {};

TEST_P(DecodeReal, WholeRevolutionsWithTheirPacketsPointsAndTimes) {
  const Expected& e = GetParam();
  SALOAM_REQUIRE_DATA(pcap, e.pcap);
  SALOAM_REQUIRE_DATA(calib, e.calib);
  Decoded d;
  decode(pcap, e.model, calib, /*partial=*/false, 0.9F, d);
  // Without partial scans the first one (no cut at its start) is dropped; the last one began
  // at a cut and is closed by the end of the stream: it is emitted, and says so.
  ASSERT_EQ(d.scans.size(), e.full_scans + 1);
  EXPECT_EQ(d.scans.back().close_reason, ScanCloseReason::kEndOfStream);
  EXPECT_EQ(d.scans.back().packet_count, e.last_partial_packets);
  d.scans.pop_back();
  for (std::size_t i = 0; i < d.scans.size(); ++i) {
    const Scan& scan = d.scans[i];
    SCOPED_TRACE("scan " + std::to_string(i));
    EXPECT_EQ(scan.sequence, i);
    EXPECT_EQ(scan.close_reason, ScanCloseReason::kAzimuthCut);
    EXPECT_GE(scan.packet_count, e.min_packets);
    EXPECT_LE(scan.packet_count, e.max_packets);
    EXPECT_GE(scan.points.size(), e.min_points);
    EXPECT_LE(scan.points.size(), e.max_points);
    EXPECT_LE(scan.points.size(), std::size_t{scan.packet_count} * 384) << "at most one return per channel";
    EXPECT_NEAR(scan.duration_ns * 1e-6, e.revolution_ms, 0.5);
    // Point times: firing by firing, never backwards, inside the scan.
    std::uint32_t previous_block_time = 0;
    for (std::size_t k = 0; k < scan.points.size(); ++k) {
      const LidarPoint& p = scan.points[k];
      const bool starts_block = k == 0 || p.block != scan.points[k - 1].block || p.packet != scan.points[k - 1].packet;
      if (starts_block) {
        ASSERT_GE(p.time_offset_ns, previous_block_time) << "point " << k;
        previous_block_time = p.time_offset_ns;
      }
      ASSERT_LE(p.time_offset_ns, scan.duration_ns + 120'000u) << "point " << k << ": within one block (VLP-16: 110.6 us)";
    }
    if (i > 0) {
      const Scan& before = d.scans[i - 1];
      EXPECT_NEAR((scan.device_stamp_ns - before.device_stamp_ns) * 1e-6, e.revolution_ms, 0.5);
      EXPECT_GT(scan.host_stamp_ns, before.host_stamp_ns);
    }
  }
  EXPECT_EQ(d.counters.time_jump.load(), 0u);
}

TEST_P(DecodeReal, EveryFullScanCoversTheWholeCircle) {
  const Expected& e = GetParam();
  SALOAM_REQUIRE_DATA(pcap, e.pcap);
  SALOAM_REQUIRE_DATA(calib, e.calib);
  // No minimum range: the VLP-16 capture is indoors, and with the default 0.9 m a sector of
  // about 49 deg holds only returns nearer than that.
  Decoded d;
  decode(pcap, e.model, calib, /*partial=*/false, 0.0F, d);
  ASSERT_EQ(d.scans.size(), e.full_scans + 1);
  d.scans.pop_back();  // the end-of-stream scan
  // Firings: the azimuth never jumps by more than one firing step (HDL-32E 0.19 deg, VLP-16
  // 0.8 deg), except where the decoder refused a packet.
  EXPECT_LE(d.largest_firing_step_cdeg, e.model == velodyne::Model::kHdl32e ? 25 : 90);
  EXPECT_EQ(d.firing_steps_after_a_rejected_packet, static_cast<int>(d.counters.bad_azimuth.load()));
  // Points: the VLP-16 scene has one direction near 136 deg with no echo on any laser (a gap
  // of 1.6-3.2 deg in every scan); a refused packet leaves a hole of one packet (HDL-32E
  // 2.3 deg, VLP-16 9.6 deg) in its scan.
  const int hole_cdeg = e.model == velodyne::Model::kHdl32e ? 200 : 500;  // about half a packet
  int scans_with_a_hole = 0;
  for (const Scan& scan : d.scans) {
    const int gap = largest_azimuth_gap_cdeg(scan);
    if (gap > hole_cdeg) ++scans_with_a_hole;
    EXPECT_LE(gap, e.model == velodyne::Model::kHdl32e ? 260 : 1100) << "scan " << scan.sequence;
  }
  EXPECT_EQ(scans_with_a_hole, 0);
}

TEST_P(DecodeReal, PartialScansAreTheStartAndEndOfTheCapture) {
  const Expected& e = GetParam();
  SALOAM_REQUIRE_DATA(pcap, e.pcap);
  SALOAM_REQUIRE_DATA(calib, e.calib);
  Decoded d;
  decode(pcap, e.model, calib, /*partial=*/true, 0.9F, d);
  ASSERT_EQ(d.scans.size(), e.full_scans + 2);
  // The capture starts mid-revolution (first partial: up to the first cut) and stops
  // mid-revolution (last partial: closed by the end of the stream).
  EXPECT_EQ(d.scans.front().packet_count, e.first_partial_packets);
  EXPECT_EQ(d.scans.front().close_reason, ScanCloseReason::kAzimuthCut);
  EXPECT_EQ(d.scans.back().packet_count, e.last_partial_packets);
  EXPECT_EQ(d.scans.back().close_reason, ScanCloseReason::kEndOfStream);
  EXPECT_LT(d.scans.front().duration_ns * 1e-6, e.revolution_ms);
  EXPECT_LT(d.scans.back().duration_ns * 1e-6, e.revolution_ms);

  // Packets: every data packet is decoded. One HDL-32E packet (frame 952) and one VLP-16
  // packet carry a block azimuth of 36000, the sensors' spelling of 0 deg, which the decoder
  // reads as 0 (as the ROS driver does) rather than refusing the packet.
  const std::uint64_t data_packets = e.model == velodyne::Model::kHdl32e ? 2702 : 1902;
  EXPECT_EQ(d.counters.accepted.load(), data_packets);
  EXPECT_EQ(d.counters.bad_azimuth.load(), 0u);
  EXPECT_EQ(d.counters.wrong_size.load(), 0u);
  EXPECT_EQ(d.counters.bad_bank_id.load(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Captures, DecodeReal, ::testing::Values(kHdl32e, kVlp16),
                         [](const auto& param_info) { return param_info.param.model == velodyne::Model::kHdl32e ? "Hdl32e" : "Vlp16"; });

}  // namespace
}  // namespace saloam::source
