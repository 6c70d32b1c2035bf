// saloam-label end to end: --help, refusals with clear messages, a real KITTI scan scored
// against its ground truth, and a real HDL-32E capture decoded scan by scan.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/kitti/kitti_scan.hpp"
#include "core/semantic/label_sidecar.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/test_data.hpp"

namespace saloam {
namespace {

namespace fs = std::filesystem;

using ToolRun = test::ShellResult;

ToolRun saloam_label(const std::string& arguments) {
  // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on one long sum.
  std::string command = "'";
  command += test::bin_file("saloam-label").string();
  command += "' ";
  command += arguments;
  return test::run_shell(command);
}

class SaloamLabel : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("saloam_test_label_tool_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(SaloamLabel, HelpAndRefusals) {
  const ToolRun help = saloam_label("--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.output.find("--pcap"), std::string::npos);
  EXPECT_NE(help.output.find("--truth"), std::string::npos);

  const ToolRun nothing = saloam_label("--out " + dir_.string());
  EXPECT_NE(nothing.status, 0);
  EXPECT_NE(nothing.output.find("--bin"), std::string::npos) << nothing.output;

  const ToolRun missing = saloam_label("--bin " + (dir_ / "absent.bin").string() + " --out x.label");
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.output.find("absent.bin"), std::string::npos) << missing.output;

  std::FILE* f = std::fopen((dir_ / "odd.bin").c_str(), "wb");
  std::fputs("0123456789", f);  // not a whole record
  std::fclose(f);
  const ToolRun odd = saloam_label("--bin " + (dir_ / "odd.bin").string() + " --out " + (dir_ / "odd.label").string());
  EXPECT_EQ(odd.status, 1);
  EXPECT_NE(odd.output.find("odd.bin"), std::string::npos) << odd.output;

  const ToolRun pcap_alone = saloam_label("--pcap " + (dir_ / "odd.bin").string() + " --out " + dir_.string());
  EXPECT_EQ(pcap_alone.status, 1);
  EXPECT_NE(pcap_alone.output.find("--model"), std::string::npos) << pcap_alone.output;
}

TEST_F(SaloamLabel, KittiScanWithTruth) {
  SALOAM_REQUIRE_DATA(bin, "semantickitti_seq00/sequences/00/velodyne/000000.bin");
  SALOAM_REQUIRE_DATA(truth, "semantickitti_seq00/sequences/00/labels/000000.label");
  const fs::path out = dir_ / "000000.label";
  const ToolRun run = saloam_label("--bin " + bin.string() + " --truth " + truth.string() + " --out " + out.string());
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_EQ(kitti::read_label_file(out, 124668).size(), 124668U);
  EXPECT_NE(run.output.find("points 124668"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("ms/scan"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("ground P"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("building"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("ground kinds"), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("confusion:"), std::string::npos) << run.output;
  // --confusion: one row per true class, e.g. the road's.
  const ToolRun confusion =
      saloam_label("--bin " + bin.string() + " --truth " + truth.string() + " --out " + out.string() + " --confusion");
  ASSERT_EQ(confusion.status, 0) << confusion.output;
  EXPECT_NE(confusion.output.find("confusion:"), std::string::npos) << confusion.output;
  EXPECT_NE(confusion.output.find("\n  road "), std::string::npos) << confusion.output;

  // A truth file of another scan is refused, naming it.
  SALOAM_REQUIRE_DATA(other, "semantickitti_seq00/sequences/00/labels/000001.label");
  const ToolRun wrong = saloam_label("--bin " + bin.string() + " --truth " + other.string() + " --out " + out.string());
  EXPECT_EQ(wrong.status, 1);
  EXPECT_NE(wrong.output.find("000001.label"), std::string::npos) << wrong.output;
}

TEST_F(SaloamLabel, DecodedPcapScans) {
  SALOAM_REQUIRE_DATA(pcap, "pcap_hdl32e_veloview/monterey-first-100-packets.pcap");
  SALOAM_REQUIRE_DATA(calib, "calib_ros_velodyne/32db.yaml");
  const ToolRun run = saloam_label("--pcap " + pcap.string() + " --model hdl32e --calib " + calib.string() + " --out " +
                               dir_.string() + " --sensor-height 2.0");
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("2702 delivered"), std::string::npos) << run.output;
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) files += entry.path().extension() == ".label";
  EXPECT_GE(files, 15);  // about 18 revolutions, the first (partial) dropped
  EXPECT_TRUE(fs::exists(dir_ / "000001.label"));

  // Scored against a sidecar holding its own labels, every figure is perfect: the sidecar is
  // matched to the decoded scans by sequence, point for point.
  const fs::path own = dir_ / "own.labels";
  {
    std::vector<fs::path> files_in_order;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      if (entry.path().extension() == ".label") files_in_order.push_back(entry.path());
    }
    std::sort(files_in_order.begin(), files_in_order.end());
    semantic::LabelSidecarWriter own_writer(own, {});
    for (const fs::path& file : files_in_order) {
      const auto labels = kitti::read_label_file(file, fs::file_size(file) / sizeof(semantic::LabelWord));
      own_writer.write(static_cast<std::uint32_t>(std::stoul(file.stem().string())), labels);
    }
    own_writer.close();
  }
  const ToolRun scored = saloam_label("--pcap " + pcap.string() + " --model hdl32e --calib " + calib.string() + " --out " +
                                      dir_.string() + " --sensor-height 2.0 --truth-sidecar " + own.string());
  ASSERT_EQ(scored.status, 0) << scored.output;
  EXPECT_NE(scored.output.find("ground P 100.00 R 100.00 F1 100.00"), std::string::npos) << scored.output;
  EXPECT_NE(scored.output.find("mIoU 100.0"), std::string::npos) << scored.output;

  // Read as another sensor (an HDL-64E), nothing decodes: the error points at --model.
  SALOAM_REQUIRE_DATA(calib64, "calib_ros_velodyne/64e_utexas.yaml");
  const ToolRun other = saloam_label("--pcap " + pcap.string() + " --model hdl64e-s2 --calib " + calib64.string() +
                                     " --out " + dir_.string());
  EXPECT_NE(other.status, 0);
  EXPECT_NE(other.output.find("holds no complete scan: none decoded as hdl64e-s2: is --model the sensor's?"),
            std::string::npos)
      << other.output;

  // Scoring against a sidecar whose first record has the wrong count is refused, naming the scan.
  const fs::path sidecar = dir_ / "truth.labels";
  semantic::LabelSidecarWriter writer(sidecar, {});
  writer.write(0, std::vector<semantic::LabelWord>(7, 40));
  writer.close();
  const ToolRun bad = saloam_label("--pcap " + pcap.string() + " --model hdl32e --calib " + calib.string() + " --out " +
                               dir_.string() + " --truth-sidecar " + sidecar.string());
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.output.find("truth.labels"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("scan "), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace saloam
