// Label sources: the sidecar reader/writer and the precomputed sources refuse malformed input
// with messages that name the file, the scan and the byte offset; the factory picks by name.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/kitti/kitti_scan.hpp"
#include "core/labeller/label_source_factory.hpp"
#include "core/semantic/label_sidecar.hpp"
#include "core/semantic/precomputed_labels.hpp"

namespace saloam::semantic {
namespace {

namespace fs = std::filesystem;

class LabelSourceFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("saloam_test_labels_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

Scan scan_of(std::uint64_t sequence, std::size_t points) {
  Scan scan;
  scan.sequence = sequence;
  scan.points.resize(points);
  return scan;
}

std::vector<LabelWord> words(std::size_t n, std::uint16_t base) {
  std::vector<LabelWord> w(n);
  for (std::size_t i = 0; i < n; ++i) w[i] = make_label(static_cast<std::uint16_t>(base + i % 3), static_cast<std::uint16_t>(i));
  return w;
}

// Expects `f` to throw E with every fragment in its message.
template <typename E, typename F>
void expect_error(F&& f, std::initializer_list<std::string> fragments) {
  try {
    f();
    FAIL() << "no exception";
  } catch (const E& e) {
    for (const auto& frag : fragments) EXPECT_NE(std::string(e.what()).find(frag), std::string::npos) << e.what();
  }
}

void write_bytes(const fs::path& path, const std::vector<unsigned char>& bytes) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

std::vector<unsigned char> read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST_F(LabelSourceFiles, SidecarRoundTripIsLittleEndianAndStreams) {
  const auto path = dir_ / "capture.labels";
  LabelSidecarWriter writer(path, SidecarHeader{-9000, kSidecarFlagDualReturn});
  writer.write(0, words(5, 40));
  writer.write(1, {});
  writer.write(7, words(3, 10));
  writer.close();

  const auto bytes = read_bytes(path);
  ASSERT_EQ(bytes.size(), 32U + (8 + 20) + 8 + (8 + 12));
  EXPECT_EQ(std::memcmp(bytes.data(), "SALOAMLB", 8), 0);
  EXPECT_EQ(bytes[8], 1);    // version 1, little-endian
  EXPECT_EQ(bytes[12], 32);  // header bytes
  EXPECT_EQ(bytes[16], 0xD8);  // -9000 = 0xFFFFDCD8 little-endian
  EXPECT_EQ(bytes[17], 0xDC);
  EXPECT_EQ(bytes[19], 0xFF);
  EXPECT_EQ(bytes[20], 1);   // flags: dual
  EXPECT_EQ(bytes[32 + 4], 5);  // point count of the first scan
  EXPECT_EQ(bytes[32 + 8], 40);  // first label word, semantic 40, instance 0

  LabelSidecarReader reader(path);
  EXPECT_EQ(reader.header().cut_azimuth_cdeg, -9000);
  EXPECT_EQ(reader.header().flags, kSidecarFlagDualReturn);
  SidecarScan s;
  ASSERT_TRUE(reader.next(s));
  EXPECT_EQ(s.scan_sequence, 0U);
  EXPECT_EQ(s.labels, words(5, 40));
  ASSERT_TRUE(reader.next(s));
  EXPECT_TRUE(s.labels.empty());
  ASSERT_TRUE(reader.next(s));
  EXPECT_EQ(s.scan_sequence, 7U);
  EXPECT_EQ(s.labels, words(3, 10));
  EXPECT_FALSE(reader.next(s));
}

TEST_F(LabelSourceFiles, SidecarRefusesBadHeaders) {
  const auto good = dir_ / "good.labels";
  LabelSidecarWriter(good, {}).close();
  const auto header = read_bytes(good);
  ASSERT_EQ(header.size(), 32U);

  auto bad = header;
  bad[0] = 'X';
  write_bytes(dir_ / "magic.labels", bad);
  expect_error<LabelSidecarError>([&] { LabelSidecarReader r(dir_ / "magic.labels"); }, {"magic.labels", "bad magic"});

  bad = header;
  bad[8] = 2;
  write_bytes(dir_ / "version.labels", bad);
  expect_error<LabelSidecarError>([&] { LabelSidecarReader r(dir_ / "version.labels"); }, {"version 2"});

  bad = header;
  bad[12] = 16;
  write_bytes(dir_ / "size.labels", bad);
  expect_error<LabelSidecarError>([&] { LabelSidecarReader r(dir_ / "size.labels"); }, {"16-byte header"});
  bad[12] = 40;  // longer than the file
  write_bytes(dir_ / "size.labels", bad);
  expect_error<LabelSidecarError>([&] { LabelSidecarReader r(dir_ / "size.labels"); }, {"40-byte header"});
  // A longer header is skipped.
  bad.resize(40, 0);
  write_bytes(dir_ / "longer.labels", bad);
  LabelSidecarReader longer(dir_ / "longer.labels");
  SidecarScan none;
  EXPECT_FALSE(longer.next(none));

  write_bytes(dir_ / "short.labels", std::vector<unsigned char>(header.begin(), header.begin() + 20));
  expect_error<LabelSidecarError>([&] { LabelSidecarReader r(dir_ / "short.labels"); }, {"truncated", "20 bytes"});

  expect_error<LabelSidecarError>([&] { LabelSidecarReader r(dir_ / "absent.labels"); }, {"cannot open", "absent.labels"});
}

TEST_F(LabelSourceFiles, SidecarTruncationNamesScanAndOffset) {
  const auto path = dir_ / "cut.labels";
  LabelSidecarWriter writer(path, {});
  writer.write(3, words(4, 50));
  writer.write(4, words(4, 50));
  writer.close();
  auto bytes = read_bytes(path);
  const std::size_t second = 32 + 8 + 16;  // offset of the second record
  bytes.resize(bytes.size() - 6);          // cut into the second record's labels
  write_bytes(path, bytes);

  LabelSidecarReader reader(path);
  SidecarScan s;
  ASSERT_TRUE(reader.next(s));
  expect_error<LabelSidecarError>([&] { reader.next(s); },
                                  {"cut.labels", "truncated in scan 4", "byte " + std::to_string(second)});

  // A record header cut short.
  bytes.resize(second + 5);
  write_bytes(path, bytes);
  LabelSidecarReader short_reader(path);
  ASSERT_TRUE(short_reader.next(s));
  expect_error<LabelSidecarError>([&] { short_reader.next(s); }, {"truncated at byte " + std::to_string(second)});
}

TEST_F(LabelSourceFiles, SidecarSourceMatchesScansBySequence) {
  const auto path = dir_ / "seq.labels";
  LabelSidecarWriter writer(path, {});
  writer.write(0, words(2, 40));
  writer.write(1, words(3, 40));
  writer.write(2, words(4, 40));
  writer.write(5, words(2, 40));
  writer.close();

  SidecarLabels source(path);
  ScanLabels out;
  source.label(scan_of(0, 2), out);
  EXPECT_EQ(out.words.size(), 2U);
  EXPECT_TRUE(out.carries_motion);
  source.label(scan_of(2, 4), out);  // scan 1 was skipped by the pipeline: its record is passed over
  EXPECT_EQ(out.words, words(4, 40));
  // Scan 3 has no record: refused, and the record of scan 5 is kept for later.
  expect_error<LabelSourceError>([&] { source.label(scan_of(3, 2), out); }, {"scan 3", "no record", "scan 5"});
  source.label(scan_of(5, 2), out);
  EXPECT_EQ(out.words.size(), 2U);
  expect_error<LabelSourceError>([&] { source.label(scan_of(6, 2), out); }, {"scan 6", "ended before"});
}

TEST_F(LabelSourceFiles, SidecarSourceRefusesCountMismatch) {
  const auto path = dir_ / "count.labels";
  LabelSidecarWriter writer(path, {});
  writer.write(9, words(3, 40));
  writer.close();
  SidecarLabels source(path);
  ScanLabels out;
  expect_error<LabelSourceError>([&] { source.label(scan_of(9, 4), out); }, {"scan 9", "3 labels for 4 points"});
}

TEST_F(LabelSourceFiles, KittiLabelFilesByScanIndex) {
  fs::create_directories(dir_ / "labels");
  kitti::write_label_file(dir_ / "labels" / "000012.label", words(3, 70));
  KittiLabelFiles source(dir_, 10);  // scan 22 <- 000012.label
  ScanLabels out;
  source.label(scan_of(22, 3), out);
  EXPECT_EQ(out.words, words(3, 70));
  EXPECT_TRUE(out.carries_motion);
  expect_error<LabelSourceError>([&] { source.label(scan_of(22, 5), out); }, {"scan 22", "000012.label", "3 labels", "5 points"});
  expect_error<LabelSourceError>([&] { source.label(scan_of(23, 3), out); }, {"scan 23", "000013.label", "does not exist"});
  expect_error<LabelSourceError>([&] { source.label(scan_of(4, 3), out); }, {"scan 4", "precedes"});
}

TEST_F(LabelSourceFiles, FactoryChoosesByName) {
  using labeller::LabelSourceKind;
  EXPECT_EQ(labeller::parse_label_source_kind("rule-based"), LabelSourceKind::kRuleBased);
  EXPECT_EQ(labeller::parse_label_source_kind("sidecar"), LabelSourceKind::kSidecar);
  EXPECT_EQ(labeller::parse_label_source_kind("kitti-label-files"), LabelSourceKind::kKittiLabelFiles);
  EXPECT_EQ(labeller::parse_label_source_kind("neural"), std::nullopt);

  labeller::LabelSourceConfig config;
  EXPECT_EQ(labeller::make_label_source(config)->name(), "rule-based");
  config.kind = LabelSourceKind::kKittiLabelFiles;
  config.path = dir_ / "nowhere";
  expect_error<LabelSourceError>([&] { labeller::make_label_source(config); }, {"nowhere"});
  config.kind = LabelSourceKind::kSidecar;
  expect_error<LabelSourceError>([&] { labeller::make_label_source(config); }, {"nowhere", "cannot open"});

  // The rule-based source labels every point and says its labels carry no motion.
  auto source = labeller::make_label_source({});
  Scan scan = scan_of(0, 0);
  ScanLabels out;
  out.carries_motion = true;
  source->label(scan, out);
  EXPECT_TRUE(out.words.empty());
  EXPECT_FALSE(out.carries_motion);
}

}  // namespace
}  // namespace saloam::semantic
