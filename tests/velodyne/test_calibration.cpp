// Calibration loaders: the real files in ../shared/data, our nominal files, and bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>

#include "drivers/velodyne/calibration.hpp"
#include "tests/support/test_data.hpp"

namespace saloam::velodyne {
namespace {

/// Replaces the first `from` (which must occur) by `to`.
std::string replaced(const std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return text;
  return text.substr(0, at) + to + text.substr(at + from.size());
}

std::string expect_error(const std::string& text, const std::string& source = "bad.yaml") {
  try {
    (void)parse_calibration_yaml(text, source);
  } catch (const CalibrationError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no CalibrationError for:\n" << text.substr(0, 400);
  return {};
}

std::string small_yaml(const std::string& laser1_vert = "-0.1", const std::string& extra = "") {
  return "distance_resolution: 0.002\nnum_lasers: 2\nlasers:\n"
         "- {laser_id: 0, rot_correction: 0.01, vert_correction: 0.05, dist_correction: 1.2, dist_correction_x: 1.2,\n"
         "   dist_correction_y: 1.2, vert_offset_correction: 0.2, focal_distance: 0, focal_slope: 0}\n"
         "- {laser_id: 1, rot_correction: -0.01, vert_correction: " +
         laser1_vert + ", dist_correction: 1.3, dist_correction_x: 1.3,\n" +
         "   dist_correction_y: 1.3, vert_offset_correction: 0.2, focal_distance: 0, focal_slope: 0" + extra + "}\n";
}

TEST(Calibration, SmallYamlParsesWithRosDefaults) {
  const Calibration cal = parse_calibration_yaml(small_yaml(), "small.yaml");
  ASSERT_EQ(cal.laser_count(), 2);
  EXPECT_DOUBLE_EQ(cal.lasers[1].vert_correction_rad, -0.1);
  EXPECT_FALSE(cal.lasers[0].two_pt_correction_available);  // absent -> false, as ROS
  EXPECT_EQ(cal.lasers[0].horiz_offset_m, 0.0);
  EXPECT_EQ(cal.lasers[0].min_intensity, 0.0);
  EXPECT_EQ(cal.lasers[0].max_intensity, 255.0);
  EXPECT_EQ(cal.ring[0], 1);  // +0.05 rad is above -0.1 rad
  EXPECT_EQ(cal.ring[1], 0);
  EXPECT_EQ(cal.lasers[1].source_line, 6);
}

TEST(Calibration, RosYamlRoundTripIsExact) {
  const Calibration cal = parse_calibration_yaml(small_yaml("-0.123456789012345678"), "small.yaml");
  const Calibration again = parse_calibration_yaml(to_ros_yaml(cal), "again.yaml");
  ASSERT_EQ(again.laser_count(), cal.laser_count());
  for (int i = 0; i < cal.laser_count(); ++i) {
    const auto& a = cal.lasers[static_cast<std::size_t>(i)];
    const auto& b = again.lasers[static_cast<std::size_t>(i)];
    EXPECT_EQ(a.vert_correction_rad, b.vert_correction_rad);
    EXPECT_EQ(a.rot_correction_rad, b.rot_correction_rad);
    EXPECT_EQ(a.dist_correction_m, b.dist_correction_m);
    EXPECT_EQ(a.two_pt_correction_available, b.two_pt_correction_available);
  }
}

TEST(Calibration, SharedRosFilesLoadWithTheirLaserCounts) {
  const std::pair<const char*, int> files[] = {
      {"calib_ros_velodyne/64e_utexas.yaml", 64}, {"calib_ros_velodyne/64e_s2.1-sztaki.yaml", 64},
      {"calib_ros_velodyne/64e_s3-xiesc.yaml", 64}, {"calib_ros_velodyne/32db.yaml", 32},
      {"calib_ros_velodyne/VLP16db.yaml", 16},     {"calib_ros_velodyne/64e_s2.1-sztaki.xml", 64},
      {"calib_veloview/HDL-64.xml", 64},            {"calib_veloview/HDL-32.xml", 32},
      {"calib_veloview/VLP-16.xml", 16},            {"calib_libvelodyne/calib-HDL-64E.xml", 64}};
  for (const auto& [relative, lasers] : files) {
    SALOAM_REQUIRE_DATA(path, relative);
    const Calibration cal = load_calibration(path);
    ASSERT_EQ(cal.laser_count(), lasers) << relative;
    // Rings are a permutation ordered by vertical angle.
    std::vector<int> laser_of_ring(static_cast<std::size_t>(lasers), -1);
    for (int l = 0; l < lasers; ++l) laser_of_ring[cal.ring[static_cast<std::size_t>(l)]] = l;
    for (int r = 1; r < lasers; ++r) {
      ASSERT_GE(laser_of_ring[static_cast<std::size_t>(r)], 0) << relative;
      EXPECT_LE(cal.lasers[static_cast<std::size_t>(laser_of_ring[static_cast<std::size_t>(r - 1)])].vert_correction_rad,
                cal.lasers[static_cast<std::size_t>(laser_of_ring[static_cast<std::size_t>(r)])].vert_correction_rad)
          << relative << " ring " << r;
    }
  }
}

// The same SZTAKI unit as ROS YAML (made by gen_calibration.py) and as Velodyne db.xml.
TEST(Calibration, SztakiYamlAndXmlAgree) {
  SALOAM_REQUIRE_DATA(yaml_path, "calib_ros_velodyne/64e_s2.1-sztaki.yaml");
  SALOAM_REQUIRE_DATA(xml_path, "calib_ros_velodyne/64e_s2.1-sztaki.xml");
  const Calibration yaml = load_calibration(yaml_path);
  const Calibration xml = load_calibration(xml_path);
  ASSERT_EQ(yaml.laser_count(), 64);
  ASSERT_EQ(xml.laser_count(), 64);
  EXPECT_DOUBLE_EQ(yaml.distance_resolution_m, xml.distance_resolution_m);
  std::vector<double> xml_nonzero_min;
  for (int i = 0; i < 64; ++i) {
    const auto& y = yaml.lasers[static_cast<std::size_t>(i)];
    const auto& x = xml.lasers[static_cast<std::size_t>(i)];
    EXPECT_NEAR(y.rot_correction_rad, x.rot_correction_rad, 1e-12) << i;
    EXPECT_NEAR(y.vert_correction_rad, x.vert_correction_rad, 1e-12) << i;
    EXPECT_NEAR(y.dist_correction_m, x.dist_correction_m, 1e-12) << i;
    EXPECT_NEAR(y.dist_correction_x_m, x.dist_correction_x_m, 1e-12) << i;
    EXPECT_NEAR(y.dist_correction_y_m, x.dist_correction_y_m, 1e-12) << i;
    EXPECT_NEAR(y.vert_offset_m, x.vert_offset_m, 1e-12) << i;
    EXPECT_NEAR(y.horiz_offset_m, x.horiz_offset_m, 1e-12) << i;
    EXPECT_NEAR(y.focal_distance_m, x.focal_distance_m, 1e-12) << i;  // 1200 cm == 12.0 m
    EXPECT_NEAR(y.focal_slope, x.focal_slope, 1e-12) << i;
    EXPECT_EQ(y.two_pt_correction_available, x.two_pt_correction_available) << i;
    EXPECT_EQ(yaml.ring[static_cast<std::size_t>(i)], xml.ring[static_cast<std::size_t>(i)]) << i;
    if (x.min_intensity != 0.0) xml_nonzero_min.push_back(x.min_intensity);
  }
  // The intensity limits differ: gen_calibration.py appends each non-default min_intensity to
  // the next free laser instead of laser `index`, so the YAML holds the XML's non-zero values
  // packed from laser 0 on. We read db.xml by index; this pins the known YAML defect.
  ASSERT_EQ(xml_nonzero_min.size(), 44U);
  for (std::size_t i = 0; i < xml_nonzero_min.size(); ++i) {
    EXPECT_EQ(yaml.lasers[i].min_intensity, xml_nonzero_min[i]) << i;
  }
  EXPECT_EQ(xml.lasers[0].min_intensity, 0.0);
  EXPECT_EQ(yaml.lasers[0].min_intensity, 30.0);
}

TEST(Calibration, NominalFilesArePlausibleHdl64e) {
  const auto source_dir = test::env_path("SALOAM_SOURCE_DIR");
  ASSERT_FALSE(source_dir.empty());
  for (const char* name : {"hdl64e_s2_nominal.yaml", "hdl64e_s3_nominal.yaml"}) {
    const Calibration cal = load_calibration(source_dir / "config/calibration" / name);
    ASSERT_EQ(cal.laser_count(), 64) << name;
    constexpr double kDeg = std::numbers::pi / 180.0;
    for (int i = 0; i < 64; ++i) {
      const double v = cal.lasers[static_cast<std::size_t>(i)].vert_correction_rad / kDeg;
      if (i < 32) {
        EXPECT_LE(v, 2.0 + 1e-9) << name << " laser " << i;
        EXPECT_GE(v, -8.34) << name << " laser " << i;
      } else {
        EXPECT_LE(v, -8.82) << name << " laser " << i;
        EXPECT_GE(v, -24.34) << name << " laser " << i;
      }
    }
    EXPECT_NE(cal.ring[0], 0);  // interleaved ids: ring and laser id differ
  }
}

TEST(CalibrationBadInput, MissingLaserIsNamed) {
  std::string text = small_yaml();
  text = replaced(text, "laser_id: 1", "laser_id: 2");
  const std::string message = expect_error(text);
  EXPECT_NE(message.find("bad.yaml"), std::string::npos) << message;
  EXPECT_NE(message.find("missing lasers 1"), std::string::npos) << message;
}

TEST(CalibrationBadInput, WrongNumLasers) {
  std::string text = small_yaml();
  text = replaced(text, "num_lasers: 2", "num_lasers: 3");
  EXPECT_NE(expect_error(text).find("num_lasers is 3 but 'lasers' lists 2"), std::string::npos);
}

TEST(CalibrationBadInput, NanIsNamedWithFieldAndLaser) {
  const std::string message = expect_error(small_yaml(".nan"));
  EXPECT_NE(message.find("laser 1"), std::string::npos) << message;
  EXPECT_NE(message.find("vert_correction"), std::string::npos) << message;
  EXPECT_NE(message.find("finite"), std::string::npos) << message;
}

TEST(CalibrationBadInput, DegreesInYamlAreRefused) {
  const std::string message = expect_error(small_yaml("-8.5"));
  EXPECT_NE(message.find("laser 1 (line 6): vert_correction = -8.5"), std::string::npos) << message;
  EXPECT_NE(message.find("degrees where radians belong"), std::string::npos) << message;
}

TEST(CalibrationBadInput, CentimetresInYamlAreRefused) {
  std::string text = small_yaml();
  text = replaced(text, "dist_correction: 1.3", "dist_correction: 130");
  EXPECT_NE(expect_error(text).find("centimetres where metres belong"), std::string::npos);
}

TEST(CalibrationBadInput, DuplicateAndMissingFields) {
  std::string dup = small_yaml();
  dup = replaced(dup, "laser_id: 1", "laser_id: 0");
  EXPECT_NE(expect_error(dup).find("laser_id 0 appears twice (lines 4 and 6)"), std::string::npos);
  std::string missing = small_yaml();
  missing = replaced(missing, "focal_slope: 0}", "}");
  EXPECT_NE(expect_error(missing).find("laser 0 (line 4): missing field 'focal_slope'"), std::string::npos);
  EXPECT_NE(expect_error(small_yaml("abc")).find("field 'vert_correction' (line 6) is not a number: 'abc'"),
            std::string::npos);
}

// A laser id far outside any model must be refused by name, not sized into a table of that
// many lasers (2e9 ids would allocate 8 GB) or cast from a double that does not fit an int.
TEST(CalibrationBadInput, HugeLaserIdIsRefused) {
  for (const char* id : {"2000000000", "1e20", "-3e12", "64"}) {
    std::string text = small_yaml();
    text = replaced(text, "laser_id: 1", std::string("laser_id: ") + id);
    const std::string message = expect_error(text);
    EXPECT_NE(message.find("bad.yaml"), std::string::npos) << id << ": " << message;
    EXPECT_NE(message.find("laser"), std::string::npos) << id << ": " << message;
    EXPECT_EQ(message.find("missing lasers"), std::string::npos) << id << ": " << message.substr(0, 200);
  }
  Calibration cal = parse_calibration_yaml(small_yaml(), "small.yaml");
  cal.lasers[1].laser_id = 2'000'000'000;
  try {
    finalize_calibration(cal);
    FAIL() << "accepted laser id 2e9";
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("laser_id 2000000000 is outside 0..63"), std::string::npos) << e.what();
  }
}

TEST(CalibrationBadInput, ModelLaserCountMismatch) {
  Calibration cal = parse_calibration_yaml(small_yaml(), "small.yaml");
  try {
    finalize_calibration(cal, 64);
    FAIL() << "accepted 2 lasers for a 64-laser model";
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("missing lasers 2, 3"), std::string::npos) << e.what();
  }
}

TEST(CalibrationBadInput, GarbageEmptyAndMissingFiles) {
  const auto dir = std::filesystem::temp_directory_path() / "saloam_test_calibration";
  std::filesystem::create_directories(dir);
  const auto write = [&](const char* name, const std::string& content) {
    std::ofstream(dir / name, std::ios::binary) << content;
    return dir / name;
  };
  const auto error_of = [](const std::filesystem::path& path) -> std::string {
    try {
      (void)load_calibration(path);
    } catch (const CalibrationError& e) {
      return e.what();
    }
    return "no error";
  };
  std::string garbage(512, '\0');
  for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<char>((i * 131 + 7) % 256);
  const std::string garbage_error = error_of(write("garbage.bin", garbage));
  EXPECT_NE(garbage_error.find("garbage.bin"), std::string::npos) << garbage_error;
  EXPECT_NE(error_of(write("empty.yaml", "  \n")).find("empty calibration file"), std::string::npos);
  EXPECT_NE(error_of(dir / "absent.yaml").find("cannot open"), std::string::npos);
  EXPECT_NE(error_of(write("list.yaml", "- 1\n- 2\n")).find("not a calibration file"), std::string::npos);
  EXPECT_NE(error_of(write("broken.xml", "<boost_serialization><DB>")).find("not valid XML"), std::string::npos);
  EXPECT_NE(error_of(write("other.xml", "<html><body/></html>")).find("not a Velodyne db.xml"), std::string::npos);
  const std::string bad_number = error_of(write(
      "bad_number.xml",
      "<boost_serialization><DB><points_><item><px><id_>0</id_><rotCorrection_>x1</rotCorrection_>"
      "<vertCorrection_>1</vertCorrection_><distCorrection_>100</distCorrection_></px></item></points_></DB>"
      "</boost_serialization>"));
  EXPECT_NE(bad_number.find("<rotCorrection_> is not a number: 'x1'"), std::string::npos) << bad_number;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace saloam::velodyne
