#pragma once
// Map export: every point of the cube map to a binary PCD (v0.7, PCL's layout) or a binary
// little-endian PLY, with its labels, stability and kind, so that the map can be inspected
// (CloudCompare, pcl_viewer) and its ghosts counted offline.
//
// Fields, in this order in both formats:
//   x y z (float32, world frame, m), label (uint32, SemanticKITTI word), truth_label (uint32),
//   stability (float32, log-odds), observations (uint16), group (uint8, semantic::LabelGroup),
//   kind (uint8: 0 edge, 1 plane).

#include <filesystem>
#include <stdexcept>
#include <vector>

#include "core/map/cube_map.hpp"

namespace saloam::map {

class MapFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class MapFormat { kPcd, kPly };

struct ExportedPoint {
  MapPoint point;
  FeatureKind kind = FeatureKind::kPlane;
};

/// Every point of the map, cube by cube in slot order, edges before planes in each cube.
std::vector<ExportedPoint> collect_points(const CubeMap& map);

/// Writes `points`; throws MapFileError naming the path when it cannot be written.
void write_map(const std::vector<ExportedPoint>& points, const std::filesystem::path& path, MapFormat format);

/// Reads a file written by write_map (either format); throws MapFileError naming the path and
/// what is wrong (header line, field list, truncated data).
std::vector<ExportedPoint> read_map(const std::filesystem::path& path);

}  // namespace saloam::map
