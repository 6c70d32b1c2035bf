// saloamd's config: the shipped file is the built-in defaults, documented key by key, and every
// class of mistake is refused at start-up naming the key (and line).

#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "daemon/settings/daemon_config.hpp"
#include "tests/support/test_data.hpp"

namespace saloam::settings {
namespace {

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::filesystem::path shipped_file() { return test::env_path("SALOAM_SOURCE_DIR") / "config" / "saloamd.yaml"; }

std::string error_of(const std::string& text) {
  try {
    validate(parse_config(text, "bad.yaml"));
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(DaemonConfig, ShippedFileIsTheDocumentedDefaults) {
  const std::string expected = default_config_yaml();
  const std::string shipped = slurp(shipped_file());
  if (shipped != expected) {
    const auto out = test::env_path("SALOAM_BUILD_DIR") / "tests" / "saloamd.yaml.expected";
    std::ofstream(out) << expected;
    FAIL() << "config/saloamd.yaml differs from the built-in defaults; the expected text is in " << out
           << " (build/bin/saloamd --print-default-config > config/saloamd.yaml)";
  }
}

TEST(DaemonConfig, ShippedFileReadsBackToTheDefaults) {
  const DaemonConfig shipped = load_config(shipped_file());
  EXPECT_EQ(flatten(shipped), flatten(DaemonConfig{}));
}

// Independent of the printer: parse the shipped file as YAML and check that every leaf key has
// a comment just above it naming its default, and that the file has every key the daemon reads.
TEST(DaemonConfig, EveryKeyOfTheShippedFileIsDocumented) {
  std::istringstream lines(slurp(shipped_file()));
  std::string line, comment;
  std::set<std::string> documented;
  std::vector<std::string> path;
  while (std::getline(lines, line)) {
    const auto first = line.find_first_not_of(' ');
    if (first == std::string::npos) continue;
    if (line[first] == '#') {
      comment += line.substr(first) + " ";
      continue;
    }
    const std::size_t depth = first / 2;
    path.resize(depth);
    const auto colon = line.find(':');
    ASSERT_NE(colon, std::string::npos) << line;
    const std::string key = line.substr(first, colon - first);
    const bool leaf = colon + 1 < line.size();
    path.push_back(key);
    EXPECT_FALSE(comment.empty()) << "key " << key << " has no comment";
    if (leaf) {
      std::string full;
      for (const auto& part : path) full += (full.empty() ? "" : ".") + part;
      EXPECT_NE(comment.find("Default: "), std::string::npos) << full << ": the comment does not state the default";
      documented.insert(full);
    }
    comment.clear();
  }
  for (const auto& [key, value] : flatten(DaemonConfig{})) EXPECT_TRUE(documented.contains(key)) << key;
  EXPECT_EQ(documented.size(), flatten(DaemonConfig{}).size());
  // And yaml-cpp agrees that it is a mapping of sections.
  const YAML::Node root = YAML::LoadFile(shipped_file().string());
  EXPECT_TRUE(root["sensor"].IsMap());
}

TEST(DaemonConfig, ReadsValuesOverTheDefaults) {
  const DaemonConfig c = parse_config("input:\n  udp:\n    port: 2369\ncan:\n  format: fd\n  interface: vcan1\n");
  EXPECT_EQ(c.input.udp.port, 2369);
  EXPECT_EQ(c.can.format, can::CanFormat::kFd);
  EXPECT_EQ(c.can.interface, "vcan1");
  EXPECT_EQ(c.udp.pose_port, 5600);
  EXPECT_EQ(parse_config("input:\n  pcap:\n    rate: 2.5\n").input.pcap.rate.factor, 2.5);
}

TEST(DaemonConfig, UnknownKeyIsRefusedWithPathAndLine) {
  EXPECT_EQ(error_of("can:\n  interface: can0\n  intreface: can1\n"), "bad.yaml: can.intreface (line 3): unknown key");
  EXPECT_EQ(error_of("odometri:\n  x: 1\n"), "bad.yaml: odometri (line 1): unknown key");
}

TEST(DaemonConfig, WrongTypeIsRefused) {
  EXPECT_EQ(error_of("udp:\n  pose_port: fast\n"), "bad.yaml: udp.pose_port (line 2): expected an integer, got 'fast'");
  EXPECT_EQ(error_of("can:\n  enabled: 3\n"), "bad.yaml: can.enabled (line 2): expected true or false, got '3'");
  EXPECT_EQ(error_of("sensor: hdl64e\n"), "bad.yaml: sensor (line 1): expected a mapping of keys");
}

TEST(DaemonConfig, OutOfRangeIsRefused) {
  EXPECT_EQ(error_of("status:\n  sensor_timeout_ms: 5\n"),
            "bad.yaml: status.sensor_timeout_ms (line 2): 5 is outside [10, 60000]");
  EXPECT_EQ(error_of("decoder:\n  max_range_m: 200\n"), "bad.yaml: decoder.max_range_m (line 2): 200 is outside [1, 131]");
  EXPECT_EQ(error_of("input:\n  ring_packets: 1000\n"), "bad.yaml: input.ring_packets (line 2): must be a power of two");
  EXPECT_EQ(error_of("mapping:\n  dynamic_filter:\n    min_supported_fraction: 2\n"),
            "bad.yaml: mapping.dynamic_filter.min_supported_fraction (line 3): 2 is outside [0, 1]");
  // An integer too large or negative for a 16-bit port is out of range, not "not an integer".
  EXPECT_EQ(error_of("udp:\n  pose_port: 70000\n"), "bad.yaml: udp.pose_port (line 2): 70000 is outside [1, 65535]");
  EXPECT_EQ(error_of("udp:\n  pose_port: -1\n"), "bad.yaml: udp.pose_port (line 2): -1 is outside [1, 65535]");
}

// A range gate whose far end is not beyond its near end would keep no point: refused, naming
// the far end, in each of the three gates (decoder, filter 1, filter 2's image).
TEST(DaemonConfig, ARangeGateThatKeepsNothingIsRefused) {
  EXPECT_EQ(error_of("odometry:\n  filter:\n    min_range_m: 50\n    max_range_m: 10\n"),
            "bad.yaml: odometry.filter.max_range_m (line 4): 10 m is not beyond min_range_m (50 m): the gate would "
            "keep nothing");
  EXPECT_EQ(error_of("decoder:\n  min_range_m: 5\n  max_range_m: 5\n"),
            "bad.yaml: decoder.max_range_m (line 3): 5 m is not beyond min_range_m (5 m): the gate would keep nothing");
  EXPECT_NE(error_of("mapping:\n  visibility:\n    min_range_m: 30\n    max_range_m: 20\n")
                .find("mapping.visibility.max_range_m (line 4): 20 m is not beyond min_range_m (30 m)"),
            std::string::npos);
  EXPECT_NO_THROW((void)parse_config("odometry:\n  filter:\n    min_range_m: 2\n    max_range_m: 100\n"));
}

// More sharp edges per sector than edges in all (which count the sharp ones) contradicts itself.
TEST(DaemonConfig, MoreSharpEdgesThanEdgesIsRefused) {
  EXPECT_EQ(error_of("odometry:\n  features:\n    max_sharp_per_sector: 30\n    max_edges_per_sector: 20\n"),
            "bad.yaml: odometry.features.max_sharp_per_sector (line 3): 30 is more than max_edges_per_sector (20), "
            "which counts the sharp edges too");
}

TEST(DaemonConfig, LabelPartsThatAreNotIncreasingAnglesAreRefused) {
  EXPECT_EQ(error_of("labels:\n  parts_deg: \"310 150\"\n"),
            "bad.yaml: labels.parts_deg (line 2): '310 150': part ends must increase within (0, 360) degrees, 0.01 "
            "deg apart at least");
  EXPECT_EQ(error_of("labels:\n  parts_deg: \"150 north\"\n"),
            "bad.yaml: labels.parts_deg (line 2): '150 north': 'north' is not a number of degrees");
  EXPECT_EQ(error_of("labels:\n  part_margin_deg: 120\n"),
            "bad.yaml: labels.part_margin_deg (line 2): 120 is outside [0, 90]");
}

TEST(DaemonConfig, BadChoiceIsRefused) {
  EXPECT_EQ(error_of("sensor:\n  model: hdl128\n"),
            "bad.yaml: sensor.model (line 2): 'hdl128' is not one of: hdl64e-s2, hdl64e-s2.1, hdl64e-s3, hdl32e, vlp16");
  EXPECT_EQ(error_of("input:\n  pcap:\n    rate: slow\n"),
            "bad.yaml: input.pcap.rate (line 3): 'slow' is not capture, max or a positive factor");
}

TEST(DaemonConfig, MissingOrBrokenFileIsRefused) {
  try {
    (void)load_config("/nonexistent/saloamd.yaml");
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/saloamd.yaml: cannot open the config file");
  }
  EXPECT_NE(error_of("can: [\n").find("bad.yaml: line "), std::string::npos);
}

TEST(DaemonConfig, InconsistentCombinationsAreRefused) {
  EXPECT_EQ(error_of("input:\n  source: pcap\n"), "input.pcap.path: input.source is pcap but no capture is given");
  EXPECT_EQ(error_of("sensor:\n  return_mode: dual\n"), "sensor.return_mode: dual is not available on the hdl64e-s2");
  EXPECT_EQ(error_of("udp:\n  status_port: 5600\n"), "udp.status_port 5600: must differ from udp.pose_port");
  EXPECT_EQ(error_of("labels:\n  source: sidecar\n"),
            "labels.sidecar: labels.source is sidecar but no sidecar file is given");
  EXPECT_EQ(error_of("labels:\n  source: none\n"),
            "labels.source, odometry.features.mode: semantic features need labels: use labels.source rules or "
            "odometry.features.mode geometric");
  EXPECT_EQ(error_of("pipeline:\n  input_capacity: 32\n"),
            "pipeline.result_capacity: must be more than 2 * pipeline.input_capacity + 2 (the publisher would make "
            "odometry wait)");
  EXPECT_EQ(error_of("pipeline:\n  mode: lockstep\n"),
            "pipeline.mode: lockstep waits for slow stages, which a live sensor cannot: use real-time or auto");
  EXPECT_EQ(error_of("can:\n  enabled: false\nudp:\n  enabled: false\n"),
            "can.enabled, udp.enabled: both off, the poses would go nowhere");
  EXPECT_EQ(error_of("sensor:\n  calibration: missing.yaml\n").find("sensor.calibration: '"), 0U);
}

}  // namespace
}  // namespace saloam::settings
