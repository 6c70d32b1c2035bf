// ROS YAML calibration (velodyne_pointcloud/params): metres and radians. Required and optional
// keys follow the ROS reader (calibration.cc): two_pt_correction_available, horiz_offset_correction,
// min_intensity and max_intensity may be absent (false, 0, 0, 255); the rest must be present.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>

#include "drivers/velodyne/calibration.hpp"

namespace saloam::velodyne {

namespace {

int line_of(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

struct LaserContext {
  const std::string& source;
  std::size_t index;  // position in the `lasers` list
  int laser_id;       // -1 until parsed
  int line;

  std::string describe() const {
    const std::string who = laser_id >= 0 ? fmt::format("laser {}", laser_id) : fmt::format("lasers[{}]", index);
    return fmt::format("{}: {} (line {})", source, who, line);
  }
};

double read_number(const YAML::Node& laser, const char* key, const LaserContext& ctx, bool required,
                   double fallback) {
  const YAML::Node value = laser[key];
  if (!value) {
    if (required) throw CalibrationError(fmt::format("{}: missing field '{}'", ctx.describe(), key));
    return fallback;
  }
  try {
    return value.as<double>();
  } catch (const YAML::Exception&) {
    throw CalibrationError(fmt::format("{}: field '{}' (line {}) is not a number: '{}'", ctx.describe(), key,
                                       line_of(value), value.IsScalar() ? value.Scalar() : std::string("<not a scalar>")));
  }
}

bool read_bool(const YAML::Node& laser, const char* key, const LaserContext& ctx) {
  const YAML::Node value = laser[key];
  if (!value) return false;
  try {
    return value.as<bool>();
  } catch (const YAML::Exception&) {
    throw CalibrationError(fmt::format("{}: field '{}' is not true/false", ctx.describe(), key));
  }
}

LaserCalibration read_laser(const YAML::Node& node, const LaserContext& base) {
  LaserContext ctx = base;
  if (!node.IsMap()) throw CalibrationError(fmt::format("{}: a laser entry must be a map", ctx.describe()));
  LaserCalibration l;
  l.source_line = ctx.line;
  const double id = read_number(node, "laser_id", ctx, true, 0.0);
  // Bounded before the cast: a double beyond int's range does not convert (undefined).
  if (!(std::abs(id) <= 1e6) || id != std::floor(id)) {
    throw CalibrationError(fmt::format("{}: laser_id {} is not an integer laser index", ctx.describe(), id));
  }
  l.laser_id = static_cast<int>(id);
  ctx.laser_id = l.laser_id;
  l.rot_correction_rad = read_number(node, "rot_correction", ctx, true, 0.0);
  l.vert_correction_rad = read_number(node, "vert_correction", ctx, true, 0.0);
  l.dist_correction_m = read_number(node, "dist_correction", ctx, true, 0.0);
  l.two_pt_correction_available = read_bool(node, "two_pt_correction_available", ctx);
  l.dist_correction_x_m = read_number(node, "dist_correction_x", ctx, true, 0.0);
  l.dist_correction_y_m = read_number(node, "dist_correction_y", ctx, true, 0.0);
  l.vert_offset_m = read_number(node, "vert_offset_correction", ctx, true, 0.0);
  l.horiz_offset_m = read_number(node, "horiz_offset_correction", ctx, false, 0.0);
  l.max_intensity = read_number(node, "max_intensity", ctx, false, 255.0);
  l.min_intensity = read_number(node, "min_intensity", ctx, false, 0.0);
  l.focal_distance_m = read_number(node, "focal_distance", ctx, true, 0.0);
  l.focal_slope = read_number(node, "focal_slope", ctx, true, 0.0);
  return l;
}

}  // namespace

Calibration parse_calibration_yaml(std::string_view text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw CalibrationError(fmt::format("{}: line {}: not valid YAML: {}", source, e.mark.line + 1, e.msg));
  }
  if (!root.IsMap() || !root["lasers"]) {
    throw CalibrationError(fmt::format(
        "{}: not a calibration file: expected a ROS YAML map with a 'lasers' list, or a Velodyne db.xml", source));
  }
  Calibration cal;
  cal.source = source;
  const YAML::Node lasers = root["lasers"];
  if (!lasers.IsSequence() || lasers.size() == 0) {
    throw CalibrationError(fmt::format("{}: line {}: 'lasers' must be a non-empty list", source, line_of(lasers)));
  }
  const auto top_number = [&](const char* key) {
    const YAML::Node value = root[key];
    if (!value) throw CalibrationError(fmt::format("{}: missing '{}'", source, key));
    try {
      return value.as<double>();
    } catch (const YAML::Exception&) {
      throw CalibrationError(fmt::format("{}: line {}: '{}' is not a number", source, line_of(value), key));
    }
  };
  const double declared = top_number("num_lasers");
  if (declared != static_cast<double>(lasers.size())) {
    throw CalibrationError(fmt::format("{}: num_lasers is {} but 'lasers' lists {} (missing lasers?)", source,
                                       declared, lasers.size()));
  }
  cal.distance_resolution_m = top_number("distance_resolution");
  for (std::size_t i = 0; i < lasers.size(); ++i) {
    const YAML::Node node = lasers[i];
    cal.lasers.push_back(read_laser(node, LaserContext{source, i, -1, line_of(node)}));
  }
  finalize_calibration(cal);
  return cal;
}

}  // namespace saloam::velodyne
