// Point file writers: exact headers, binary record layouts read back field by field, CSV
// values that parse back to the same floats, KITTI .bin through core/kitti, and errors.

#include <gtest/gtest.h>

#include <unistd.h>

#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/kitti/kitti_scan.hpp"
#include "core/pointio/point_files.hpp"

namespace saloam::pointio {
namespace {

class PointFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("saloam-pointio-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    scan_.sequence = 7;
    scan_.device_stamp_ns = 123456789;
    for (int i = 0; i < 3; ++i) {
      LidarPoint p;
      p.x_m = 1.5F + static_cast<float>(i);
      p.y_m = -2.25F * static_cast<float>(i);
      p.z_m = 0.1F;  // not exactly representable: the CSV must still round-trip
      p.range_m = 3.0F + static_cast<float>(i) / 3.0F;
      p.intensity = 100.0F + static_cast<float>(i);
      p.time_offset_ns = 46'080u * static_cast<std::uint32_t>(i) + 1;
      p.azimuth_cdeg = static_cast<std::uint16_t>(35999 - i);
      p.packet = static_cast<std::uint16_t>(300 + i);
      p.laser_id = static_cast<std::uint8_t>(60 + i);
      p.ring = static_cast<std::uint8_t>(10 + i);
      p.block = static_cast<std::uint8_t>(11 - i);
      p.channel = static_cast<std::uint8_t>(31 - i);
      p.return_id = static_cast<ReturnId>(i);
      p.flags = i == 2 ? kPointDuplicateReturn : 0;
      scan_.points.push_back(p);
    }
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  static std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  template <typename T>
  static T field(const std::string& bytes, std::size_t offset) {
    T value;
    std::memcpy(&value, bytes.data() + offset, sizeof value);
    return value;
  }

  std::filesystem::path dir_;
  Scan scan_;
};

TEST_F(PointFiles, CsvHasTheDocumentedColumnsAndRoundTripsFloats) {
  const auto path = dir_ / "scan.csv";
  write_scan(path, scan_, PointFormat::kCsv);
  std::istringstream in(read_text(path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "scan,packet,block,channel,laser,ring,azimuth_cdeg,range_m,x,y,z,intensity,time_ns,return");
  for (const LidarPoint& p : scan_.points) {
    ASSERT_TRUE(std::getline(in, line));
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 14u) << line;
    auto as_float = [](const std::string& text) {
      float value = 0;
      std::from_chars(text.data(), text.data() + text.size(), value);
      return value;
    };
    EXPECT_EQ(cells[0], "7");
    EXPECT_EQ(cells[1], std::to_string(p.packet));
    EXPECT_EQ(cells[2], std::to_string(p.block));
    EXPECT_EQ(cells[3], std::to_string(p.channel));
    EXPECT_EQ(cells[4], std::to_string(p.laser_id));
    EXPECT_EQ(cells[5], std::to_string(p.ring));
    EXPECT_EQ(cells[6], std::to_string(p.azimuth_cdeg));
    EXPECT_EQ(as_float(cells[7]), p.range_m);
    EXPECT_EQ(as_float(cells[8]), p.x_m);
    EXPECT_EQ(as_float(cells[9]), p.y_m);
    EXPECT_EQ(as_float(cells[10]), p.z_m);
    EXPECT_EQ(cells[10], "0.1") << "shortest round-tripping form";
    EXPECT_EQ(as_float(cells[11]), p.intensity);
    EXPECT_EQ(cells[12], std::to_string(p.time_offset_ns));
    EXPECT_EQ(cells[13], std::to_string(static_cast<int>(p.return_id)));
  }
  EXPECT_FALSE(std::getline(in, line));
}

TEST_F(PointFiles, PlyIsBinaryLittleEndianWithEveryField) {
  const auto path = dir_ / "scan.ply";
  write_scan(path, scan_, PointFormat::kPly);
  const std::string bytes = read_text(path);
  const std::string expected_header =
      "ply\nformat binary_little_endian 1.0\n"
      "comment saloam scan 7 device_stamp_ns 123456789 host_stamp_ns 0 close azimuth-cut\n"
      "element vertex 3\n"
      "property float x\nproperty float y\nproperty float z\nproperty float intensity\nproperty float range\n"
      "property uint time_ns\nproperty ushort azimuth_cdeg\n"
      "property uchar laser\nproperty uchar ring\nproperty uchar return\nproperty uchar flags\n"
      "end_header\n";
  ASSERT_EQ(bytes.substr(0, expected_header.size()), expected_header);
  constexpr std::size_t kRecord = 5 * 4 + 4 + 2 + 4;
  ASSERT_EQ(bytes.size(), expected_header.size() + 3 * kRecord);
  for (std::size_t i = 0; i < 3; ++i) {
    const LidarPoint& p = scan_.points[i];
    const std::size_t at = expected_header.size() + i * kRecord;
    EXPECT_EQ(field<float>(bytes, at), p.x_m);
    EXPECT_EQ(field<float>(bytes, at + 4), p.y_m);
    EXPECT_EQ(field<float>(bytes, at + 8), p.z_m);
    EXPECT_EQ(field<float>(bytes, at + 12), p.intensity);
    EXPECT_EQ(field<float>(bytes, at + 16), p.range_m);
    EXPECT_EQ(field<std::uint32_t>(bytes, at + 20), p.time_offset_ns);
    EXPECT_EQ(field<std::uint16_t>(bytes, at + 24), p.azimuth_cdeg);
    EXPECT_EQ(field<std::uint8_t>(bytes, at + 26), p.laser_id);
    EXPECT_EQ(field<std::uint8_t>(bytes, at + 27), p.ring);
    EXPECT_EQ(field<std::uint8_t>(bytes, at + 28), static_cast<std::uint8_t>(p.return_id));
    EXPECT_EQ(field<std::uint8_t>(bytes, at + 29), p.flags);
  }
}

TEST_F(PointFiles, PcdIsBinaryWithTheRosVelodyneFields) {
  const auto path = dir_ / "scan.pcd";
  write_scan(path, scan_, PointFormat::kPcd);
  const std::string bytes = read_text(path);
  const std::string expected_header =
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z intensity ring time\n"
      "SIZE 4 4 4 4 2 4\nTYPE F F F F U F\nCOUNT 1 1 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
      "POINTS 3\nDATA binary\n";
  ASSERT_EQ(bytes.substr(0, expected_header.size()), expected_header);
  constexpr std::size_t kRecord = 4 * 4 + 2 + 4;
  ASSERT_EQ(bytes.size(), expected_header.size() + 3 * kRecord);
  for (std::size_t i = 0; i < 3; ++i) {
    const LidarPoint& p = scan_.points[i];
    const std::size_t at = expected_header.size() + i * kRecord;
    EXPECT_EQ(field<float>(bytes, at), p.x_m);
    EXPECT_EQ(field<float>(bytes, at + 12), p.intensity);
    EXPECT_EQ(field<std::uint16_t>(bytes, at + 16), p.ring);
    EXPECT_FLOAT_EQ(field<float>(bytes, at + 18), static_cast<float>(p.time_offset_ns * 1e-9));
  }
}

TEST_F(PointFiles, KittiBinReadsBackThroughCoreKitti) {
  const auto path = dir_ / "000000.bin";
  write_scan(path, scan_, PointFormat::kKitti);
  const auto points = kitti::read_velodyne_bin(path);
  ASSERT_EQ(points.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(points[i].x_m, scan_.points[i].x_m);
    EXPECT_EQ(points[i].z_m, scan_.points[i].z_m);
    EXPECT_FLOAT_EQ(points[i].remission, scan_.points[i].intensity / 255.0F);
  }
}

TEST_F(PointFiles, EmptyScansGiveValidEmptyFiles) {
  Scan empty;
  write_scan(dir_ / "e.ply", empty, PointFormat::kPly);
  write_scan(dir_ / "e.pcd", empty, PointFormat::kPcd);
  write_scan(dir_ / "e.csv", empty, PointFormat::kCsv);
  EXPECT_NE(read_text(dir_ / "e.ply").find("element vertex 0\n"), std::string::npos);
  EXPECT_NE(read_text(dir_ / "e.pcd").find("POINTS 0\n"), std::string::npos);
  EXPECT_EQ(read_text(dir_ / "e.csv"), std::string(kCsvHeader) + "\n");
  write_scan(dir_ / "none", empty, PointFormat::kNone);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "none"));
}

TEST_F(PointFiles, SameScanSameBytes) {
  for (PointFormat format : {PointFormat::kCsv, PointFormat::kPly, PointFormat::kPcd, PointFormat::kKitti}) {
    write_scan(dir_ / "a", scan_, format);
    write_scan(dir_ / "b", scan_, format);
    EXPECT_EQ(read_text(dir_ / "a"), read_text(dir_ / "b")) << to_string(format);
  }
}

TEST_F(PointFiles, UnwritablePathsAreNamed) {
  for (PointFormat format : {PointFormat::kCsv, PointFormat::kPly, PointFormat::kPcd, PointFormat::kKitti}) {
    const auto path = dir_ / "no-such-dir" / "x";
    try {
      write_scan(path, scan_, format);
      FAIL() << "expected PointFileError for " << to_string(format);
    } catch (const PointFileError& e) {
      EXPECT_NE(std::string(e.what()).find("no-such-dir"), std::string::npos) << e.what();
    }
  }
  // A full disk shows only when the file is flushed; it must be an error in every format.
  if (!std::filesystem::exists("/dev/full")) return;
  for (PointFormat format : {PointFormat::kCsv, PointFormat::kPly, PointFormat::kPcd, PointFormat::kKitti}) {
    try {
      write_scan("/dev/full", scan_, format);
      ADD_FAILURE() << "a full disk went unnoticed for " << to_string(format);
    } catch (const PointFileError& e) {
      EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
    }
  }
}

TEST(PointFormat, ParsesNamesAndExtensions) {
  EXPECT_EQ(parse_point_format("csv"), PointFormat::kCsv);
  EXPECT_EQ(parse_point_format("kitti"), PointFormat::kKitti);
  EXPECT_EQ(parse_point_format("none"), PointFormat::kNone);
  EXPECT_EQ(parse_point_format("PLY"), std::nullopt);
  EXPECT_EQ(file_extension(PointFormat::kKitti), ".bin");
  EXPECT_EQ(file_extension(PointFormat::kPcd), ".pcd");
}

}  // namespace
}  // namespace saloam::pointio
