// Scan assembly: per-firing cut with split packets, stall, time jump, hour roll-over, dual
// return, per-point times.

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "drivers/velodyne/decoder.hpp"
#include "drivers/velodyne/encoder.hpp"
#include "drivers/velodyne/scan_assembler.hpp"
#include "tests/velodyne/velodyne_test_util.hpp"

namespace saloam::velodyne {
namespace {

/// A simulated HDL-64E stream: firings `step_cdeg` apart in azimuth and one firing period apart
/// in time; host time follows device time.
struct Stream {
  Model model = Model::kHdl64eS2;
  ReturnMode mode = ReturnMode::kStrongest;
  Calibration calibration = test_util::nominal_calibration();
  PacketEncoder encoder{model, mode, calibration};
  Decoder decoder{model, mode, calibration};
  PacketCounters counters;
  std::uint32_t azimuth = 17000;
  int step_cdeg = 18;
  std::uint32_t stamp_us = 1'000'000;
  std::int64_t host_ns = 1'700'000'000'000'000'000;
  std::uint64_t seed = 1;
  std::uint64_t decoded_points = 0;

  Stream() = default;
  Stream(Model m, ReturnMode r, const char* calibration_name)
      : model(m), mode(r), calibration(test_util::nominal_calibration(calibration_name)),
        encoder(m, r, calibration), decoder(m, r, calibration) {}

  std::uint32_t packet_us() const {
    return static_cast<std::uint32_t>(encoder.firings_per_packet()) * encoder.schedule().firing_period_ns() / 1000;
  }

  /// Encodes and decodes the next packet.
  const DecodedPacket& next() {
    auto firings = test_util::random_firings(encoder.firings_per_packet(), 0, 0, seed++);
    for (auto& f : firings) {
      f.azimuth_cdeg = static_cast<std::uint16_t>(azimuth % 36000);
      azimuth += static_cast<std::uint32_t>(step_cdeg);
    }
    RawPacket packet;
    encoder.encode(firings, stamp_us % kMicrosecondsPerHour, packet);
    packet.host_stamp_ns = host_ns;
    stamp_us += packet_us();
    host_ns += static_cast<std::int64_t>(packet_us()) * 1000;
    EXPECT_EQ(decoder.decode(packet, decoded, counters), PacketStatus::kAccepted);
    decoded_points += decoded.point_count;
    return decoded;
  }

  DecodedPacket decoded;
};

struct Collector {
  std::vector<Scan> scans;
  ScanAssembler::Sink sink() {
    return [this](Scan&& scan) { scans.push_back(std::move(scan)); };
  }
};

TEST(ScanAssembler, CutsPerFiringAndSplitsThePacket) {
  Stream stream;
  Collector out;
  ScanAssemblerConfig config;
  config.emit_partial_scans = true;
  ScanAssembler assembler(config, out.sink());
  // Firing k has azimuth 17000 + 18 k: the first past 18000 is k = 56 (18008), the 3rd firing
  // of packet 9 (firings 54..59): packet 9 is split 2 / 4.
  for (int p = 0; p < 1200; ++p) assembler.push(stream.next(), stream.counters);
  assembler.finish();
  ASSERT_GE(out.scans.size(), 3U);
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < out.scans.size(); ++i) {
    const Scan& scan = out.scans[i];
    total += scan.points.size();
    EXPECT_EQ(scan.sequence, i);
    EXPECT_EQ(scan.close_reason, i + 1 < out.scans.size() ? ScanCloseReason::kAzimuthCut : ScanCloseReason::kEndOfStream);
    if (i > 0) {
      // Starts at the first firing at or past 180 deg, and the previous scan ended before it.
      EXPECT_GE(scan.points.front().azimuth_cdeg, 18000);
      EXPECT_LT(scan.points.front().azimuth_cdeg, 18000 + 18);
      EXPECT_LT(out.scans[i - 1].points.back().azimuth_cdeg, 18000);
      EXPECT_GE(out.scans[i - 1].points.back().azimuth_cdeg, 18000 - 18);
      // The crossing packet is in both scans, unless the cut fell between two packets.
      const bool split = scan.points.front().block / 2 != 0;
      EXPECT_EQ(out.scans[i - 1].host_last_packet_ns, scan.host_stamp_ns - (split ? 0 : 288'000));
      EXPECT_EQ(scan.device_stamp_ns - out.scans[i - 1].device_stamp_ns,
                out.scans[i - 1].duration_ns + 48'000);  // consecutive firings, 48 us apart
    }
  }
  EXPECT_EQ(total, stream.decoded_points);  // no point lost or duplicated
  // Scan 0 holds firings 0..55: packets 0..9, of which 9 is split after its 2nd firing.
  EXPECT_EQ(out.scans[0].packet_count, 10U);
  EXPECT_EQ(out.scans[0].points.back().packet, 9);
  EXPECT_EQ(out.scans[0].points.back().block / 2, 1);  // firing 1 of packet 9
  EXPECT_EQ(out.scans[1].points.front().block / 2, 2);  // firing 2 of the same packet
  EXPECT_EQ(out.scans[1].points.front().packet, 0);
  // A full revolution: 36000 / 18 = 2000 firings of 48 us.
  EXPECT_EQ(out.scans[1].duration_ns, 1999U * 48'000U);
  EXPECT_EQ(out.scans[1].packet_count, 334U);  // firings 56..2055: packets 9..342, both ends split
}

// A buffer handed back is filled by the next scan (no fresh allocation on the packet thread),
// emptied first, and scans come out the same as without recycling.
TEST(ScanAssembler, RecycledBufferCarriesTheNextScan) {
  Stream plain_stream, recycled_stream;
  Collector plain;
  std::vector<Scan> recycled;
  const LidarPoint* recycled_data = nullptr;
  ScanAssembler reference(ScanAssemblerConfig{}, plain.sink());
  ScanAssembler assembler(ScanAssemblerConfig{}, [&](Scan&& scan) { recycled.push_back(std::move(scan)); });
  for (int p = 0; p < 1200; ++p) {
    reference.push(plain_stream.next(), plain_stream.counters);
    assembler.push(recycled_stream.next(), recycled_stream.counters);
    if (recycled.size() == 1 && recycled_data == nullptr) {
      // Scan 1 is open by now and has its buffer: the next one (scan 2) takes this one.
      std::vector<LidarPoint> old = recycled.front().points;  // a copy, full of scan 0's points
      old.reserve(400000);  // more than the assembler reserves for a scan: no reallocation
      recycled_data = old.data();
      EXPECT_FALSE(assembler.has_spare());
      assembler.recycle(std::move(old));
      EXPECT_TRUE(assembler.has_spare());
    }
  }
  EXPECT_FALSE(assembler.has_spare());  // scan 2 took it
  reference.finish();
  assembler.finish();
  ASSERT_EQ(recycled.size(), plain.scans.size());
  ASSERT_GE(recycled.size(), 3U);
  EXPECT_EQ(recycled[2].points.data(), recycled_data);
  for (std::size_t i = 0; i < recycled.size(); ++i) {
    ASSERT_EQ(recycled[i].points.size(), plain.scans[i].points.size()) << "scan " << i;
    for (std::size_t k = 0; k < recycled[i].points.size(); ++k) {
      ASSERT_EQ(recycled[i].points[k].azimuth_cdeg, plain.scans[i].points[k].azimuth_cdeg);
      ASSERT_EQ(recycled[i].points[k].time_offset_ns, plain.scans[i].points[k].time_offset_ns);
      ASSERT_EQ(recycled[i].points[k].x_m, plain.scans[i].points[k].x_m);
    }
  }
}

TEST(ScanAssembler, DropsPartialScansByDefault) {
  Stream stream;
  Collector out;
  ScanAssembler assembler(ScanAssemblerConfig{}, out.sink());
  // 800 packets = 4800 firings; cuts at firings 56, 2056, 4056.
  for (int p = 0; p < 800; ++p) assembler.push(stream.next(), stream.counters);
  assembler.finish();
  EXPECT_EQ(assembler.partial_scans_dropped(), 1U);
  ASSERT_EQ(out.scans.size(), 3U);
  EXPECT_EQ(out.scans[0].sequence, 0U);
  EXPECT_GE(out.scans[0].points.front().azimuth_cdeg, 18000);
}

// The scan finish() closes ends with the data, short of the cut: a partial scan. It is emitted
// by default (kitti2pcap and the simulator need a recording's last packets) and dropped, and
// counted, with emit_end_of_stream_scan off (saloam-decode without --partial).
TEST(ScanAssembler, EndOfStreamScanFollowsItsOwnSwitch) {
  for (const bool keep_end : {true, false}) {
    for (const bool partial : {true, false}) {
      SCOPED_TRACE(testing::Message() << "emit_end_of_stream_scan " << keep_end << ", emit_partial_scans " << partial);
      Stream stream;
      Collector out;
      ScanAssemblerConfig config;
      config.emit_end_of_stream_scan = keep_end;
      config.emit_partial_scans = partial;
      ScanAssembler assembler(config, out.sink());
      // 800 packets = 4800 firings: cuts at firings 56, 2056, 4056; firings 4056..4799 remain.
      for (int p = 0; p < 800; ++p) assembler.push(stream.next(), stream.counters);
      assembler.finish();
      const bool end_kept = keep_end || partial;  // partial scans include the last
      ASSERT_EQ(out.scans.size(), 2U + (partial ? 1U : 0U) + (end_kept ? 1U : 0U));
      EXPECT_EQ(assembler.partial_scans_dropped(), (partial ? 0U : 1U) + (end_kept ? 0U : 1U));
      EXPECT_EQ(out.scans.back().close_reason, end_kept ? ScanCloseReason::kEndOfStream : ScanCloseReason::kAzimuthCut);
      // Only the drop of the last scan changes: sequences stay dense.
      for (std::size_t i = 0; i < out.scans.size(); ++i) EXPECT_EQ(out.scans[i].sequence, i);
    }
  }
}

// Time offsets, by hand: scan 1 starts at firing 56 = firing 2 of packet 9. Packet 9's device
// stamp is 1 000 000 + 9 x 288 us; its first firing is 288 us earlier; firing 2 starts 96 us
// later. A point of packet 10 (scan packet 1), block 3 (firing 1, lower), channel 6 fired
// at packet 10's first firing + 48 + 6 (group 1) + 2.46 us; relative to the scan start:
// (288 - 96) + 48 + 6 + 2.46 = 248.46 us.
TEST(ScanAssembler, PointTimesFromTheScanStart) {
  Stream stream;
  Collector out;
  ScanAssembler assembler(ScanAssemblerConfig{}, out.sink());
  for (int p = 0; p < 300; ++p) assembler.push(stream.next(), stream.counters);  // before the 2nd cut
  ASSERT_EQ(out.scans.size(), 0U);
  assembler.finish();
  ASSERT_EQ(out.scans.size(), 1U);
  const Scan& scan = out.scans[0];
  EXPECT_EQ(scan.device_stamp_ns, (1'000'000LL + 9 * 288 - 288 + 96) * 1000);
  bool found = false;
  for (const LidarPoint& p : scan.points) {
    if (p.packet == 1 && p.block == 3 && p.channel == 6) {
      EXPECT_EQ(p.time_offset_ns, 248'460U);
      found = true;
    }
  }
  EXPECT_TRUE(found);
  EXPECT_LT(scan.points.front().time_offset_ns, 48'000U);
  // Monotonic in firing order: within a block by channel, and every point of a firing
  // before every point of the next firing.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> firing_span;  // (min, max) per firing
  int key = -1;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const LidarPoint& p = scan.points[i];
    if (i > 0 && scan.points[i - 1].packet == p.packet && scan.points[i - 1].block == p.block) {
      EXPECT_LT(scan.points[i - 1].time_offset_ns, p.time_offset_ns);
    }
    const int k = p.packet * 16 + p.block / 2;
    if (k != key) {
      firing_span.emplace_back(p.time_offset_ns, p.time_offset_ns);
      key = k;
    }
    firing_span.back().first = std::min(firing_span.back().first, p.time_offset_ns);
    firing_span.back().second = std::max(firing_span.back().second, p.time_offset_ns);
  }
  for (std::size_t f = 1; f < firing_span.size(); ++f) EXPECT_GT(firing_span[f].first, firing_span[f - 1].second);
}

TEST(ScanAssembler, StallClosesTheScanWithOrWithoutAPacket) {
  Stream stream;
  Collector out;
  ScanAssembler assembler(ScanAssemblerConfig{}, out.sink());
  for (int p = 0; p < 300; ++p) assembler.push(stream.next(), stream.counters);  // a scan open since the cut
  const std::int64_t last_host = stream.host_ns - 288'000;
  assembler.poll(last_host + 299'000'000);
  EXPECT_TRUE(out.scans.empty());
  assembler.poll(last_host + 301'000'000);
  ASSERT_EQ(out.scans.size(), 1U);
  EXPECT_EQ(out.scans[0].close_reason, ScanCloseReason::kStall);
  // A packet after a gap closes the open scan itself; the next scan is partial until the cut.
  Collector out2;
  Stream stream2;
  ScanAssembler assembler2(ScanAssemblerConfig{}, out2.sink());
  for (int p = 0; p < 300; ++p) assembler2.push(stream2.next(), stream2.counters);
  stream2.host_ns += 500'000'000;
  assembler2.push(stream2.next(), stream2.counters);
  ASSERT_EQ(out2.scans.size(), 1U);
  EXPECT_EQ(out2.scans[0].close_reason, ScanCloseReason::kStall);
  EXPECT_EQ(stream2.counters.time_jump.load(), 0U);  // device time kept going
}

TEST(ScanAssembler, TimeJumpsAreCountedAndClose) {
  for (const std::int64_t jump_us : {60'000LL, -1'000LL}) {
    Stream stream;
    Collector out;
    ScanAssembler assembler(ScanAssemblerConfig{}, out.sink());
    for (int p = 0; p < 300; ++p) assembler.push(stream.next(), stream.counters);
    stream.stamp_us = static_cast<std::uint32_t>(stream.stamp_us + jump_us);
    assembler.push(stream.next(), stream.counters);
    EXPECT_EQ(stream.counters.time_jump.load(), 1U) << jump_us;
    ASSERT_EQ(out.scans.size(), 1U);
    EXPECT_EQ(out.scans[0].close_reason, ScanCloseReason::kTimeJump);
    for (int p = 0; p < 400; ++p) assembler.push(stream.next(), stream.counters);
    EXPECT_EQ(stream.counters.time_jump.load(), 1U);
    EXPECT_EQ(assembler.partial_scans_dropped(), 2U);  // the stream's first, and the one after the jump
  }
}

// A datagram delivered twice (same device stamp) must not append its firings again: they would
// go before the scan start (time offsets wrapping to ~4.29 s) and cut a spurious scan. Packet 9
// holds the cut (firing 56 = its firing 2), the worst place for a duplicate.
TEST(ScanAssembler, DuplicatedPacketIsDroppedAndCounted) {
  Stream stream;
  Collector out;
  ScanAssemblerConfig config;
  config.emit_partial_scans = true;
  ScanAssembler assembler(config, out.sink());
  for (int p = 0; p < 10; ++p) assembler.push(stream.next(), stream.counters);
  assembler.push(stream.decoded, stream.counters);  // packet 9 again
  for (int p = 10; p < 800; ++p) assembler.push(stream.next(), stream.counters);
  assembler.finish();
  EXPECT_EQ(stream.counters.time_jump.load(), 1U);
  ASSERT_EQ(out.scans.size(), 4U);  // cuts at firings 56, 2056 and 4056 only
  std::uint64_t total = 0;
  for (const Scan& scan : out.scans) {
    total += scan.points.size();
    EXPECT_LT(scan.duration_ns, 101'000'000U);
    for (std::size_t i = 1; i < scan.points.size(); ++i) {
      EXPECT_LE(scan.points[i].time_offset_ns, scan.duration_ns + 48'000U) << scan.sequence << " point " << i;
    }
  }
  EXPECT_EQ(total, stream.decoded_points);  // every point once
  EXPECT_EQ(out.scans[1].duration_ns, 1999U * 48'000U);
}

// Device time that advances by less than a packet lasts (stamps closer together than the
// firings they cover, as saloam-kitti2pcap writes them) puts a packet's first firings before
// the previous packet's last. The packet is kept with its device times; a point before the
// scan start (packet 10 overlaps the firing of packet 9 that opened scan 1) gets offset 0
// rather than wrapping to ~4.29 s, and the scan's duration is that of its latest firing.
TEST(ScanAssembler, OverlappingPacketIsKeptWithoutWrappingTime) {
  Stream stream;
  Collector out;
  ScanAssemblerConfig config;
  config.emit_partial_scans = true;
  ScanAssembler assembler(config, out.sink());
  for (int p = 0; p < 10; ++p) assembler.push(stream.next(), stream.counters);
  stream.stamp_us -= 200;  // packet 10's first firing 8 us before scan 1's first (packet 9's third)
  assembler.push(stream.next(), stream.counters);
  stream.stamp_us += 200;
  for (int p = 11; p < 800; ++p) assembler.push(stream.next(), stream.counters);
  assembler.finish();
  EXPECT_EQ(stream.counters.time_jump.load(), 0U);
  ASSERT_EQ(out.scans.size(), 4U);
  std::uint64_t total = 0;
  for (const Scan& scan : out.scans) {
    total += scan.points.size();
    EXPECT_LT(scan.duration_ns, 101'000'000U);
    for (const LidarPoint& point : scan.points) {
      EXPECT_LE(point.time_offset_ns, scan.duration_ns + 48'000U) << scan.sequence;
    }
  }
  EXPECT_EQ(total, stream.decoded_points);  // every point once
  EXPECT_EQ(out.scans[1].duration_ns, 1999U * 48'000U);
  // Packet 10's first firing went to the scan start, its later ones keep their device times.
  const Scan& scan1 = out.scans[1];
  const auto first_of_packet10 = std::find_if(scan1.points.begin(), scan1.points.end(),
                                              [](const LidarPoint& p) { return p.packet == 1; });
  ASSERT_NE(first_of_packet10, scan1.points.end());
  EXPECT_EQ(first_of_packet10->time_offset_ns, 0U);
}

TEST(ScanAssembler, HourRollOverIsUnwrapped) {
  Stream stream;
  stream.stamp_us = kMicrosecondsPerHour - 150'000;  // the hour turns during the second scan
  Collector out;
  ScanAssembler assembler(ScanAssemblerConfig{}, out.sink());
  for (int p = 0; p < 1500; ++p) assembler.push(stream.next(), stream.counters);
  assembler.finish();
  EXPECT_EQ(stream.counters.time_jump.load(), 0U);
  ASSERT_GE(out.scans.size(), 3U);
  for (std::size_t i = 1; i < out.scans.size(); ++i) {
    EXPECT_EQ(out.scans[i].device_stamp_ns - out.scans[i - 1].device_stamp_ns,
              static_cast<std::int64_t>(out.scans[i - 1].duration_ns) + 48'000);
  }
  EXPECT_GT(out.scans.back().device_stamp_ns, static_cast<std::int64_t>(kMicrosecondsPerHour) * 1000);
  for (const Scan& scan : out.scans) EXPECT_LT(scan.points.back().time_offset_ns, 101'000'000U);
}

// `packets` packets of a stream starting 1 s past the hour, packet 200 with a corrupt stamp.
std::vector<Scan> scans_with_corrupt_stamp(std::uint32_t corrupt_stamp_us, int packets, std::uint64_t& time_jumps) {
  Stream stream;
  Collector out;
  ScanAssembler assembler(ScanAssemblerConfig{}, out.sink());
  for (int p = 0; p < packets; ++p) {
    DecodedPacket packet = stream.next();
    if (p == 200) packet.device_stamp_us = corrupt_stamp_us;
    assembler.push(packet, stream.counters);
  }
  assembler.finish();
  time_jumps = stream.counters.time_jump.load();
  return std::move(out.scans);
}

// The device counts microseconds within the hour: a stamp of an hour or more is corrupt. It
// used to be taken as a forward jump and the next good stamp as the hour roll-over, so every
// later scan was stamped an hour late. It is dropped and counted in time_jump instead.
TEST(ScanAssembler, StampBeyondTheHourIsDroppedWithoutShiftingTime) {
  std::uint64_t time_jumps = 0;
  const std::vector<Scan> scans = scans_with_corrupt_stamp(4'000'000'000U, 500, time_jumps);  // above 3.6e9 us
  EXPECT_EQ(time_jumps, 1U);
  ASSERT_GE(scans.size(), 2U);
  for (std::size_t i = 1; i < scans.size(); ++i) {
    EXPECT_EQ(scans[i].device_stamp_ns - scans[i - 1].device_stamp_ns,
              static_cast<std::int64_t>(scans[i - 1].duration_ns) + 48'000);
  }
  // Stream time starts at 1 s past the hour and lasts 500 x 288 us: well within the hour.
  for (const Scan& scan : scans) EXPECT_LT(scan.device_stamp_ns, 2'000'000'000) << scan.sequence;
}

// The mirror case: near the end of the hour, a corrupt stamp just past the top of the hour looks
// like the roll-over; the next good stamp, a moment before the hour again, takes it back.
TEST(ScanAssembler, ARollOverTakenBackIsUndone) {
  Stream stream;
  stream.stamp_us = kMicrosecondsPerHour - 400'000;  // 0.4 s before the hour: no real roll-over
  Collector out;
  ScanAssembler assembler(ScanAssemblerConfig{}, out.sink());
  for (int p = 0; p < 1000; ++p) {
    DecodedPacket packet = stream.next();
    if (p == 200) packet.device_stamp_us = 1'000'000U;  // 1 s past the hour
    assembler.push(packet, stream.counters);
  }
  assembler.finish();
  EXPECT_EQ(stream.counters.time_jump.load(), 2U);
  ASSERT_GE(out.scans.size(), 2U);
  const auto hour_ns = static_cast<std::int64_t>(kMicrosecondsPerHour) * 1000;
  for (const Scan& scan : out.scans) EXPECT_LT(scan.device_stamp_ns, hour_ns) << scan.sequence;
}

// A corrupt stamp within the hour but far ahead (50 min) is a forward jump; the next good stamp
// then steps back by more than half an hour, which is no roll-over: the stream did not advance
// to the next hour, so later scans keep their times. A real roll-over across a gap of lost
// packets still unwraps.
TEST(ScanAssembler, OnlyASmallStepAcrossTheHourIsARollOver) {
  {
    std::uint64_t time_jumps = 0;
    const std::vector<Scan> scans = scans_with_corrupt_stamp(3'000'000'000U, 1000, time_jumps);
    EXPECT_EQ(time_jumps, 2U);  // there and back
    ASSERT_GE(scans.size(), 2U);
    for (const Scan& scan : scans) EXPECT_LT(scan.device_stamp_ns, 2'000'000'000) << scan.sequence;
  }
  Stream stream;
  stream.stamp_us = kMicrosecondsPerHour - 150'000;
  Collector out;
  ScanAssembler assembler(ScanAssemblerConfig{}, out.sink());
  for (int p = 0; p < 1500; ++p) {
    if (p == 600) stream.stamp_us += 100'000;  // 100 ms of packets lost across the hour
    assembler.push(stream.next(), stream.counters);
  }
  assembler.finish();
  EXPECT_EQ(stream.counters.time_jump.load(), 1U);
  ASSERT_GE(out.scans.size(), 2U);
  EXPECT_GT(out.scans.back().device_stamp_ns, static_cast<std::int64_t>(kMicrosecondsPerHour) * 1000);
  EXPECT_LT(out.scans.back().device_stamp_ns, static_cast<std::int64_t>(kMicrosecondsPerHour) * 1000 + 1'000'000'000);
}

TEST(ScanAssembler, DualReturnKeepsBothReturnsOfAFiringTogether) {
  Stream stream(Model::kHdl64eS3, ReturnMode::kDual, "hdl64e_s3_nominal.yaml");
  stream.step_cdeg = 21;  // 57.6 us per firing at 10 Hz
  Collector out;
  ScanAssemblerConfig config;
  config.emit_partial_scans = true;
  ScanAssembler assembler(config, out.sink());
  for (int p = 0; p < 1500; ++p) assembler.push(stream.next(), stream.counters);
  assembler.finish();
  ASSERT_GE(out.scans.size(), 3U);
  std::uint64_t total = 0;
  for (const Scan& scan : out.scans) {
    total += scan.points.size();
    int last = 0, strongest = 0;
    for (const LidarPoint& p : scan.points) (p.return_id == ReturnId::kLast ? last : strongest)++;
    EXPECT_GT(last, 0);
    EXPECT_GT(strongest, 0);
  }
  EXPECT_EQ(total, stream.decoded_points);
  // The first point of each later scan is a last return of the first block of its firing,
  // and the previous scan ends with the strongest returns of the previous firing.
  for (std::size_t i = 1; i < out.scans.size(); ++i) {
    EXPECT_EQ(out.scans[i].points.front().block % 4, 0);
    EXPECT_EQ(out.scans[i - 1].points.back().block % 4, 3);
  }
}

TEST(ScanAssembler, StoppedHeadClosesAfterMaxDuration) {
  Stream stream;
  stream.step_cdeg = 0;  // packets keep coming, azimuth never moves
  Collector out;
  ScanAssemblerConfig config;
  config.emit_partial_scans = true;
  ScanAssembler assembler(config, out.sink());
  for (int p = 0; p < 4000; ++p) assembler.push(stream.next(), stream.counters);  // 1.15 s
  ASSERT_EQ(out.scans.size(), 1U);
  EXPECT_EQ(out.scans[0].close_reason, ScanCloseReason::kStall);
  EXPECT_LE(out.scans[0].duration_ns, 1'000'000'000U);
}

}  // namespace
}  // namespace saloam::velodyne
