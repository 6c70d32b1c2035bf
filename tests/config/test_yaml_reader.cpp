// The config reader refuses unknown keys, wrong types and out-of-range values, naming them.

#include <gtest/gtest.h>

#include <string>

#include "daemon/config/yaml_reader.hpp"

namespace saloam::config {
namespace {

struct Sample {
  double huber_m = 0.1;
  int rounds = 2;
  unsigned port = 2368;
  bool deskew = true;
  std::string mode = "semantic";
  std::vector<double> voxel_m{0.4, 0.8};
};

Sample load(const std::string& text) {
  Sample s;
  auto reader = YamlReader::from_string(text, "test.yaml");
  reader.read("rounds", s.rounds, 1, 10);
  reader.read("port", s.port, 1U, 65535U);
  reader.read("deskew", s.deskew);
  reader.read_choice("mode", s.mode, {"semantic", "geometric"});
  reader.section("odometry", [&](YamlReader& odometry) {
    odometry.read("huber_m", s.huber_m, 1e-6, 10.0);
    odometry.read("voxel_m", s.voxel_m);
  });
  reader.finish();
  return s;
}

std::string error_of(const std::string& text) {
  try {
    (void)load(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(YamlReader, ReadsValuesAndKeepsDefaults) {
  const Sample s = load("rounds: 3\nodometry:\n  huber_m: 0.2\n  voxel_m: [0.5, 1.0]\n");
  EXPECT_EQ(s.rounds, 3);
  EXPECT_DOUBLE_EQ(s.huber_m, 0.2);
  EXPECT_EQ(s.voxel_m, (std::vector<double>{0.5, 1.0}));
  EXPECT_EQ(s.port, 2368U);
  EXPECT_TRUE(s.deskew);
  const Sample empty = load("");
  EXPECT_EQ(empty.mode, "semantic");
}

TEST(YamlReader, UnknownKeyIsNamedWithItsPathAndLine) {
  const auto error = error_of("rounds: 3\nodometry:\n  huber_m: 0.2\n  hubber: 1\n");
  EXPECT_EQ(error, "test.yaml: odometry.hubber (line 4): unknown key");
  EXPECT_NE(error_of("modes: semantic\n").find("modes (line 1): unknown key"), std::string::npos);
}

TEST(YamlReader, AKeyGivenTwiceIsRefusedWithBothLines) {
  EXPECT_EQ(error_of("rounds: 3\nport: 1\nrounds: 4\n"), "test.yaml: rounds (line 3): given twice (first at line 1)");
  EXPECT_EQ(error_of("odometry:\n  huber_m: 0.2\n  huber_m: 0.3\n"),
            "test.yaml: odometry.huber_m (line 3): given twice (first at line 2)");
  EXPECT_EQ(error_of("odometry:\n  huber_m: 0.2\nodometry:\n  voxel_m: [1]\n"),
            "test.yaml: odometry (line 3): given twice (first at line 1)");
  EXPECT_EQ(error_of("odometry:\n  huber_m: 0.2\nrounds: 3\n"), "no error");
}

TEST(YamlReader, WrongTypesAreRefused) {
  EXPECT_EQ(error_of("rounds: two\n"), "test.yaml: rounds (line 1): expected an integer, got 'two'");
  EXPECT_NE(error_of("deskew: maybe\n").find("expected true or false"), std::string::npos);
  EXPECT_NE(error_of("odometry: 3\n").find("odometry (line 1): expected a mapping"), std::string::npos);
  EXPECT_NE(error_of("odometry:\n  voxel_m: 0.4\n").find("odometry.voxel_m (line 2): expected a list"),
            std::string::npos);
  EXPECT_NE(error_of("port: -1\n").find("port"), std::string::npos);
  EXPECT_NE(error_of("odometry:\n  huber_m: .nan\n").find("finite"), std::string::npos);
}

TEST(YamlReader, RangesAndChoicesAreChecked) {
  EXPECT_EQ(error_of("rounds: 11\n"), "test.yaml: rounds (line 1): 11 is outside [1, 10]");
  EXPECT_EQ(error_of("port: 70000\n"), "test.yaml: port (line 1): 70000 is outside [1, 65535]");
  EXPECT_EQ(error_of("mode: fast\n"), "test.yaml: mode (line 1): 'fast' is not one of: semantic, geometric");
}

TEST(YamlReader, SyntaxErrorsAndMissingFilesNameTheFile) {
  EXPECT_NE(error_of("rounds: [1, 2\n").find("test.yaml: line"), std::string::npos);
  EXPECT_NE(error_of("- a\n- b\n").find("must be a YAML mapping"), std::string::npos);
  try {
    (void)YamlReader::from_file("/nonexistent/saloamd.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/saloamd.yaml: cannot open the config file");
  }
}

}  // namespace
}  // namespace saloam::config
