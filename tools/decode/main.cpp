// saloam-decode: decodes the Velodyne packets of a pcap/pcapng capture into scans, writes one
// point file per scan, and prints per-scan counts and the packet counters.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "core/pointio/point_files.hpp"
#include "drivers/source/pcap_source.hpp"
#include "drivers/velodyne/calibration.hpp"
#include "drivers/velodyne/decoder.hpp"
#include "drivers/velodyne/model.hpp"
#include "drivers/velodyne/scan_assembler.hpp"

namespace {

namespace velodyne = saloam::velodyne;
namespace pointio = saloam::pointio;
namespace source = saloam::source;

struct Options {
  std::string pcap;
  std::string model;
  std::string calib;
  std::string return_mode = "strongest";
  std::string format = "csv";
  std::string out = "scans";
  std::uint16_t port = velodyne::kDefaultDataPort;
  std::string source_address;
  std::uint16_t cut_azimuth_cdeg = velodyne::ScanAssemblerConfig{}.cut_azimuth_cdeg;
  bool partial = false;
};

// Azimuth coverage of a scan in degrees: 360 minus the largest gap between the sorted azimuths.
double azimuth_coverage_deg(const saloam::Scan& scan) {
  std::vector<bool> seen(36000, false);
  for (const auto& p : scan.points) seen[p.azimuth_cdeg % 36000] = true;
  int largest_gap = 0;
  int gap = 0;
  // Twice round, so that a gap across 0 deg is measured whole.
  for (int i = 0; i < 72000; ++i) {
    gap = seen[static_cast<std::size_t>(i % 36000)] ? 0 : gap + 1;
    largest_gap = std::max(largest_gap, std::min(gap, 36000));
  }
  return (36000 - largest_gap) / 100.0;
}

void print_counters(const velodyne::PacketCounters& c) {
  std::printf(
      "packets: received %llu, accepted %llu, wrong_size %llu, bad_bank_id %llu, bad_azimuth %llu, "
      "foreign_source %llu, not_udp %llu, time_jump %llu, ring_full %llu\n",
      static_cast<unsigned long long>(c.received.load()), static_cast<unsigned long long>(c.accepted.load()),
      static_cast<unsigned long long>(c.wrong_size.load()), static_cast<unsigned long long>(c.bad_bank_id.load()),
      static_cast<unsigned long long>(c.bad_azimuth.load()), static_cast<unsigned long long>(c.foreign_source.load()),
      static_cast<unsigned long long>(c.not_udp.load()), static_cast<unsigned long long>(c.time_jump.load()),
      static_cast<unsigned long long>(c.ring_full.load()));
}

int run(const Options& options) {
  const auto format = pointio::parse_point_format(options.format);
  if (!format) throw CLI::ValidationError("--format", fmt::format("'{}' is not csv, ply, pcd, kitti or none", options.format));
  const velodyne::Model model = velodyne::parse_model(options.model);
  const velodyne::ReturnMode mode = velodyne::parse_return_mode(options.return_mode);
  const velodyne::Calibration calibration = velodyne::load_calibration(options.calib);
  velodyne::Decoder decoder(model, mode, calibration);

  const std::filesystem::path out_dir = options.out;
  if (*format != pointio::PointFormat::kNone) std::filesystem::create_directories(out_dir);

  source::PcapSourceConfig pcap_config;
  pcap_config.path = options.pcap;
  pcap_config.destination_port = options.port;
  if (!options.source_address.empty()) pcap_config.source_ipv4 = source::resolve_ipv4(options.source_address);
  velodyne::PacketCounters counters;
  source::PcapSource pcap(pcap_config, counters);

  velodyne::ScanAssemblerConfig assembler_config;
  assembler_config.cut_azimuth_cdeg = options.cut_azimuth_cdeg;
  assembler_config.emit_partial_scans = options.partial;
  assembler_config.emit_end_of_stream_scan = options.partial;
  std::uint64_t points_written = 0;
  std::printf("scan,points,packets,duration_ms,azimuth_coverage_deg,close,device_stamp_ns,file\n");
  velodyne::ScanAssembler assembler(assembler_config, [&](saloam::Scan&& scan) {
    std::string file = "-";
    if (*format != pointio::PointFormat::kNone) {
      const auto path = out_dir / fmt::format("{:06}{}", scan.sequence, pointio::file_extension(*format));
      pointio::write_scan(path, scan, *format);
      file = path.string();
    }
    points_written += scan.points.size();
    std::printf("%llu,%zu,%u,%.3f,%.2f,%s,%lld,%s\n", static_cast<unsigned long long>(scan.sequence), scan.points.size(),
                scan.packet_count, scan.duration_ns * 1e-6, azimuth_coverage_deg(scan),
                std::string(saloam::to_string(scan.close_reason)).c_str(), static_cast<long long>(scan.device_stamp_ns),
                file.c_str());
  });

  velodyne::RawPacket packet;
  velodyne::DecodedPacket decoded;
  while (pcap.read(packet, std::chrono::milliseconds(100)) == source::ReadResult::kPacket) {
    if (decoder.decode(packet, decoded, counters) == velodyne::PacketStatus::kAccepted) assembler.push(decoded, counters);
  }
  assembler.finish();

  std::printf("scans: %llu emitted, %llu partial dropped (use --partial to keep them), %llu points\n",
              static_cast<unsigned long long>(assembler.scans_emitted()),
              static_cast<unsigned long long>(assembler.partial_scans_dropped()),
              static_cast<unsigned long long>(points_written));
  print_counters(counters);
  std::printf("pcap: %s\n", source::summarize(pcap.stats()).c_str());
  if (counters.accepted.load() == 0) {
    std::fprintf(stderr, "saloam-decode: error: no packet of %s decoded as %s (filter '%s')%s\n", options.pcap.c_str(),
                 std::string(velodyne::to_string(model)).c_str(), pcap.filter_expression().c_str(),
                 velodyne::none_decoded(counters) ? ": is --model the sensor's?" : "");
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Decodes a Velodyne pcap/pcapng capture into scans, one point file per scan.", "saloam-decode"};
  Options options;
  app.add_option("--pcap", options.pcap, "capture to decode (.pcap or .pcapng)")->required()->check(CLI::ExistingFile);
  app.add_option("--model", options.model, "hdl64e-s2, hdl64e-s2.1, hdl64e-s3, hdl32e or vlp16")->required();
  app.add_option("--calib", options.calib, "calibration: ROS YAML or Velodyne db.xml")->required()->check(CLI::ExistingFile);
  app.add_option("--return", options.return_mode, "strongest, last or dual (32E/VLP-16 follow the packets)")
      ->capture_default_str();
  app.add_option("--format", options.format, "csv, ply, pcd, kitti or none")->capture_default_str();
  app.add_option("--out", options.out, "directory for the scan files (created)")->capture_default_str();
  app.add_option("--port", options.port, "UDP destination port of the data packets (0 = any)")->capture_default_str();
  app.add_option("--source", options.source_address, "only packets from this sender address");
  app.add_option("--cut-azimuth", options.cut_azimuth_cdeg, "azimuth where scans start, 0.01 deg")
      ->capture_default_str()
      ->check(CLI::Range(0, 35999));
  app.add_flag("--partial", options.partial, "also write the partial scans: the first (and the first after a stall or time jump) and the end-of-stream one");
  CLI11_PARSE(app, argc, argv);
  try {
    return run(options);
  } catch (const CLI::Error& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "saloam-decode: error: %s\n", e.what());
    return 1;
  }
}
