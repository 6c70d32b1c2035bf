// saloam-decode run as a process on the real captures: one file per scan in each format, with
// the documented CSV columns and PLY/PCD headers, the per-scan table, the packet counters,
// byte-identical reruns, and clear failures on bad input.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "tests/source/source_fixtures.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/test_data.hpp"

namespace saloam::source {
namespace {

struct ScanRow {
  std::uint64_t scan = 0;
  std::size_t points = 0;
  std::string close;
  std::string file;
};

// The table saloam-decode prints: scan,points,packets,duration_ms,azimuth_coverage_deg,close,device_stamp_ns,file
std::vector<ScanRow> scan_rows(const std::string& out) {
  std::vector<ScanRow> rows;
  std::istringstream in(out);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "scan,points,packets,duration_ms,azimuth_coverage_deg,close,device_stamp_ns,file");
  while (std::getline(in, line) && !line.empty() && std::isdigit(static_cast<unsigned char>(line[0]))) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (cells.size() != 8) {
      ADD_FAILURE() << line;
      break;
    }
    rows.push_back({std::stoull(cells[0]), std::stoull(cells[1]), cells[5], cells[7]});
  }
  return rows;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class DecodeTool : public ::testing::Test {
 protected:
  saloam::test::RunResult decode(const std::string& pcap, const std::string& model, const std::string& calib,
                         const std::string& format, const std::filesystem::path& out,
                         const std::vector<std::string>& extra = {}) {
    const auto pcap_path = saloam::test::data_file(pcap);
    const auto calib_path = saloam::test::data_file(calib);
    if (pcap_path.empty() || calib_path.empty()) return {-2, "", ""};
    std::vector<std::string> args{"--pcap", pcap_path.string(), "--model",  model,
                                  "--calib", calib_path.string(), "--format", format, "--out", out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return saloam::test::run_tool(saloam::test::bin_file("saloam-decode"), args, dir_.path());
  }
  test::ScratchDir dir_;
};

constexpr const char* kVlp16Pcap = "pcap_vlp16_veloview/vlp-16-test-90deg-1-50-frames.pcap";
constexpr const char* kVlp16Calib = "calib_ros_velodyne/VLP16db.yaml";
constexpr const char* kHdl32ePcap = "pcap_hdl32e_veloview/monterey-first-100-packets.pcap";
constexpr const char* kHdl32eCalib = "calib_ros_velodyne/32db.yaml";

TEST_F(DecodeTool, WritesOneCsvPerScanWithTheDocumentedColumns) {
  SALOAM_REQUIRE_DATA(pcap, kVlp16Pcap);
  const auto out = dir_ / "csv";
  const auto result = decode(kVlp16Pcap, "vlp16", kVlp16Calib, "csv", out);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto rows = scan_rows(result.out);
  // Without --partial only whole revolutions: not the partial start, not the end-of-stream scan.
  ASSERT_EQ(rows.size(), 49u) << "49 whole revolutions";
  for (const ScanRow& row : rows) EXPECT_EQ(row.close, "azimuth-cut") << row.scan;
  for (const ScanRow& row : {rows.front(), rows[25], rows.back()}) {
    ASSERT_EQ(row.file, (out / fmt::format("{:06}.csv", row.scan)).string());
    std::istringstream in(read_file(row.file));
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "scan,packet,block,channel,laser,ring,azimuth_cdeg,range_m,x,y,z,intensity,time_ns,return");
    std::size_t lines = 0;
    while (std::getline(in, line)) {
      if (lines++ == 0) {
        EXPECT_EQ(std::count(line.begin(), line.end(), ','), 13) << line;
        EXPECT_EQ(line.substr(0, line.find(',')), std::to_string(row.scan));
      }
    }
    EXPECT_EQ(lines, row.points) << row.file;
  }
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(out)) ++files;
  EXPECT_EQ(files, rows.size());
  // 1902 data packets; one carries a block azimuth of 36000, which the decoder may refuse.
  const bool refused = result.out.find("accepted 1901, wrong_size 0, bad_bank_id 0, bad_azimuth 1,") != std::string::npos;
  const bool taken = result.out.find("accepted 1902, wrong_size 0, bad_bank_id 0, bad_azimuth 0,") != std::string::npos;
  EXPECT_TRUE(refused || taken) << result.out;
  EXPECT_NE(result.out.find("packets: received 2269, "), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("foreign_source 367, not_udp 0, time_jump 0, ring_full 0"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("scans: 49 emitted, 2 partial dropped"), std::string::npos) << result.out;

  // --partial adds both partial scans, the first and the end-of-stream one.
  const auto partial = decode(kVlp16Pcap, "vlp16", kVlp16Calib, "none", out, {"--partial"});
  ASSERT_EQ(partial.exit_code, 0) << partial.err;
  const auto all_rows = scan_rows(partial.out);
  ASSERT_EQ(all_rows.size(), 51u);
  EXPECT_EQ(all_rows.front().close, "azimuth-cut");
  EXPECT_EQ(all_rows.back().close, "end-of-stream");
  EXPECT_EQ(all_rows[1].points, rows[0].points);
  EXPECT_NE(partial.out.find("scans: 51 emitted, 0 partial dropped"), std::string::npos) << partial.out;
}

TEST_F(DecodeTool, PlyPcdAndKittiFilesMatchTheirPointCounts) {
  SALOAM_REQUIRE_DATA(pcap, kHdl32ePcap);
  for (const std::string format : {"ply", "pcd", "kitti"}) {
    SCOPED_TRACE(format);
    const auto out = dir_ / format;
    const auto result = decode(kHdl32ePcap, "hdl32e", kHdl32eCalib, format, out);
    ASSERT_EQ(result.exit_code, 0) << result.err;
    const auto rows = scan_rows(result.out);
    ASSERT_EQ(rows.size(), 17u) << "17 whole revolutions";
    for (const ScanRow& row : rows) {
      const std::string bytes = read_file(row.file);
      if (format == "kitti") {
        EXPECT_EQ(bytes.size(), row.points * 16) << row.file;
        continue;
      }
      const std::string end = format == "ply" ? "end_header\n" : "DATA binary\n";
      const std::size_t header = bytes.find(end);
      ASSERT_NE(header, std::string::npos) << row.file;
      const std::size_t record = format == "ply" ? 30 : 22;
      EXPECT_EQ(bytes.size(), header + end.size() + row.points * record) << row.file;
      if (format == "ply") {
        EXPECT_EQ(bytes.rfind("ply\nformat binary_little_endian 1.0\ncomment saloam scan " + std::to_string(row.scan), 0), 0u);
        EXPECT_NE(bytes.find("element vertex " + std::to_string(row.points) + "\n"), std::string::npos);
      } else {
        EXPECT_EQ(bytes.rfind("# .PCD v0.7", 0), 0u);
        EXPECT_NE(bytes.find("FIELDS x y z intensity ring time\n"), std::string::npos);
        EXPECT_NE(bytes.find("POINTS " + std::to_string(row.points) + "\n"), std::string::npos);
      }
    }
  }
}

TEST_F(DecodeTool, SameCaptureSameBytesAndNoFilesForNone) {
  SALOAM_REQUIRE_DATA(pcap, kHdl32ePcap);
  const auto first = decode(kHdl32ePcap, "hdl32e", kHdl32eCalib, "ply", dir_ / "a");
  const auto second = decode(kHdl32ePcap, "hdl32e", kHdl32eCalib, "ply", dir_ / "b");
  ASSERT_EQ(first.exit_code, 0);
  ASSERT_EQ(second.exit_code, 0);
  for (const auto& entry : std::filesystem::directory_iterator(dir_ / "a")) {
    EXPECT_EQ(read_file(entry.path()), read_file(dir_ / "b" / entry.path().filename())) << entry.path();
  }
  const auto none = decode(kHdl32ePcap, "hdl32e", kHdl32eCalib, "none", dir_ / "none");
  ASSERT_EQ(none.exit_code, 0) << none.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "none"));
  EXPECT_EQ(scan_rows(none.out).size(), 17u);
}

TEST_F(DecodeTool, BadInputFailsWithAClearMessage) {
  SALOAM_REQUIRE_DATA(pcap, kHdl32ePcap);
  SALOAM_REQUIRE_DATA(calib32, kHdl32eCalib);
  SALOAM_REQUIRE_DATA(calib64, "calib_ros_velodyne/64e_utexas.yaml");
  const auto garbage = dir_ / "garbage.pcap";
  test::write_bytes(garbage, test::numbered_payload(3, 700));
  const std::string p = pcap.string();
  const std::string c = calib32.string();
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--pcap", p, "--model", "hdl64", "--calib", c}, "unknown Velodyne model \"hdl64\""},
      {{"--pcap", p, "--model", "hdl32e", "--calib", calib64.string()}, "64 lasers, but the hdl32e has 32"},
      {{"--pcap", p, "--model", "hdl32e", "--calib", garbage.string()}, garbage.string()},
      {{"--pcap", garbage.string(), "--model", "hdl32e", "--calib", c}, "cannot read as pcap/pcapng"},
      {{"--pcap", p, "--model", "hdl32e", "--calib", c, "--format", "xyz"}, "'xyz' is not csv, ply, pcd, kitti or none"},
      {{"--pcap", p, "--model", "hdl32e", "--calib", c, "--return", "both"}, "both"},
      {{"--pcap", p, "--model", "hdl32e", "--calib", c, "--port", "9999", "--format", "none"}, "no packet of"},
      // Another sensor's packets (an HDL-32E capture read as an HDL-64E) point at --model.
      {{"--pcap", p, "--model", "hdl64e-s2", "--calib", calib64.string(), "--format", "none"},
       "decoded as hdl64e-s2 (filter '(udp dst port 2368)"},
      {{"--pcap", p, "--model", "hdl64e-s2", "--calib", calib64.string(), "--format", "none"},
       "): is --model the sensor's?"},
      {{"--pcap", p, "--calib", c}, "--model is required"},
  };
  for (const Case& k : cases) {
    const auto result = saloam::test::run_tool(saloam::test::bin_file("saloam-decode"), k.args, dir_.path());
    EXPECT_NE(result.exit_code, 0) << k.message;
    EXPECT_NE(result.err.find(k.message), std::string::npos) << "expected '" << k.message << "' in: " << result.err;
  }
  const auto help = saloam::test::run_tool(saloam::test::bin_file("saloam-decode"), {"--help"}, dir_.path());
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--format"), std::string::npos);
}

}  // namespace
}  // namespace saloam::source
