#pragma once
// Per-laser calibration of a Velodyne sensor, in metres and radians whatever the file used.
//
// Loaders: ROS YAML (metres, radians; calibration_yaml.cpp), Velodyne db.xml (centimetres,
// degrees; calibration_xml.cpp) and the HDL-64E status-stream record (status_record.hpp).
// Every loader ends in `finalize_calibration`, which refuses implausible values with a
// message naming the file, the laser and the field, sorts lasers by id and assigns rings.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace saloam::velodyne {

/// A calibration file or record that cannot be used; the message names file, laser, field.
class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The terms the ROS driver applies (rawdata.cc), one set per laser.
struct LaserCalibration {
  int laser_id = 0;                   ///< index of the laser: 64E 0-31 upper, 32-63 lower block
  double rot_correction_rad = 0.0;    ///< subtracted from the encoder azimuth
  double vert_correction_rad = 0.0;   ///< beam elevation, positive up
  double dist_correction_m = 0.0;     ///< added to every range (two-point: the value at 25.04 m)
  double dist_correction_x_m = 0.0;   ///< two-point: x correction at 2.4 m
  double dist_correction_y_m = 0.0;   ///< two-point: y correction at 1.93 m
  bool two_pt_correction_available = false;  ///< apply the x/y interpolation
  double vert_offset_m = 0.0;         ///< beam origin height above the sensor frame origin
  double horiz_offset_m = 0.0;        ///< beam origin offset perpendicular to the beam
  double focal_distance_m = 0.0;      ///< intensity: focal distance of the receiver optics
  double focal_slope = 0.0;           ///< intensity: gain of the focal correction
  double min_intensity = 0.0;         ///< corrected intensity is clamped to [min, max]
  double max_intensity = 255.0;
  bool enabled = true;                ///< db.xml may disable a laser; its returns are dropped
  int source_line = 0;                ///< line in the source file (0 if none), for messages
};

struct Calibration {
  double distance_resolution_m = 0.002;  ///< size of one raw distance unit
  std::vector<LaserCalibration> lasers;  ///< lasers[i].laser_id == i once finalized
  std::vector<std::uint8_t> ring;        ///< ring[laser]: rank by vertical angle, 0 = lowest
  std::string source;                    ///< file name or "status stream", for messages

  int laser_count() const { return static_cast<int>(lasers.size()); }
};

/// Most lasers of any supported model (the HDL-64E); laser ids are 0..63 at most.
inline constexpr int kMaxCalibrationLasers = 64;

/// Largest |vert_correction| / |rot_correction| accepted, in radians: no legacy Velodyne beam
/// is steeper than 31 deg, while the same value in degrees is almost always above 0.6.
inline constexpr double kMaxAngleRad = 0.6;

/// Validates, sorts by laser id, assigns rings. `expected_lasers` > 0 also checks the count.
/// Throws CalibrationError: "<source>: laser 12 (line 140): vert_correction = 35.2 ...".
void finalize_calibration(Calibration& calibration, int expected_lasers = 0);

/// ROS YAML (velodyne_pointcloud/params/*.yaml).
Calibration parse_calibration_yaml(std::string_view text, const std::string& source);
/// Velodyne db.xml (boost serialization archive, as written by Velodyne and VeloView).
Calibration parse_calibration_xml(std::string_view text, const std::string& source);
/// Reads a file and picks the parser by content ('<' first: db.xml, otherwise YAML).
Calibration load_calibration(const std::filesystem::path& path);
/// ROS YAML text of a calibration (shortest round-tripping decimals).
std::string to_ros_yaml(const Calibration& calibration);

}  // namespace saloam::velodyne
