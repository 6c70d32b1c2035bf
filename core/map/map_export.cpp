#include "core/map/map_export.hpp"

#include <bit>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

namespace saloam::map {
namespace {

// One record as stored: 4*3 + 4 + 4 + 4 + 2 + 1 + 1 = 28 bytes, packed, little-endian (the
// only byte order the project runs on; checked at compile time below).
constexpr std::size_t kRecordBytes = 28;
static_assert(std::endian::native == std::endian::little, "map files are written in host order");

constexpr const char* kPcdFields = "FIELDS x y z label truth_label stability observations group kind";
constexpr const char* kPlyProperties =
    "property float x\nproperty float y\nproperty float z\nproperty uint label\nproperty uint truth_label\n"
    "property float stability\nproperty ushort observations\nproperty uchar group\nproperty uchar kind\n";

template <typename T>
void put(char*& out, T value) {
  std::memcpy(out, &value, sizeof(T));
  out += sizeof(T);
}
template <typename T>
T get(const char*& in) {
  T value;
  std::memcpy(&value, in, sizeof(T));
  in += sizeof(T);
  return value;
}

void encode(const ExportedPoint& e, char* out) {
  const MapPoint& p = e.point;
  put(out, p.x_m);
  put(out, p.y_m);
  put(out, p.z_m);
  put(out, p.label);
  put(out, p.truth_label);
  put(out, p.stability);
  put(out, p.observations);
  put(out, static_cast<std::uint8_t>(p.group));
  put(out, static_cast<std::uint8_t>(e.kind));
}

ExportedPoint decode(const char* in) {
  ExportedPoint e;
  MapPoint& p = e.point;
  p.x_m = get<float>(in);
  p.y_m = get<float>(in);
  p.z_m = get<float>(in);
  p.label = get<std::uint32_t>(in);
  p.truth_label = get<std::uint32_t>(in);
  p.stability = get<float>(in);
  p.observations = get<std::uint16_t>(in);
  p.group = static_cast<semantic::LabelGroup>(get<std::uint8_t>(in));
  e.kind = static_cast<FeatureKind>(get<std::uint8_t>(in));
  return e;
}

std::string header(MapFormat format, std::size_t n) {
  std::ostringstream h;
  if (format == MapFormat::kPcd) {
    h << "# .PCD v0.7 - Point Cloud Data file format (saloam map)\nVERSION 0.7\n"
      << kPcdFields << "\nSIZE 4 4 4 4 4 4 2 1 1\nTYPE F F F U U F U U U\nCOUNT 1 1 1 1 1 1 1 1 1\n"
      << "WIDTH " << n << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA binary\n";
  } else {
    h << "ply\nformat binary_little_endian 1.0\ncomment saloam map: world frame, metres; kind 0 edge 1 plane\n"
      << "element vertex " << n << "\n" << kPlyProperties << "end_header\n";
  }
  return h.str();
}

}  // namespace

std::vector<ExportedPoint> collect_points(const CubeMap& map) {
  std::vector<std::uint32_t> slots;
  map.allocated_slots(slots);
  std::vector<ExportedPoint> points;
  points.reserve(map.point_count(FeatureKind::kEdge) + map.point_count(FeatureKind::kPlane));
  for (const std::uint32_t slot : slots) {
    for (const FeatureKind kind : {FeatureKind::kEdge, FeatureKind::kPlane}) {
      for (const MapPoint& p : map.cloud(slot, kind)) points.push_back({p, kind});
    }
  }
  return points;
}

void write_map(const std::vector<ExportedPoint>& points, const std::filesystem::path& path, MapFormat format) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw MapFileError(path.string() + ": cannot open for writing");
  const std::string text = header(format, points.size());
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  std::vector<char> data(points.size() * kRecordBytes);
  for (std::size_t i = 0; i < points.size(); ++i) encode(points[i], data.data() + i * kRecordBytes);
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  out.close();
  if (!out) throw MapFileError(path.string() + ": write failed");
}

std::vector<ExportedPoint> read_map(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapFileError(path.string() + ": cannot open");
  const auto fail = [&path](std::size_t line, const std::string& what) {
    throw MapFileError(path.string() + ":" + std::to_string(line) + ": " + what);
  };
  const auto parse_count = [&fail](const std::string& text, std::size_t line) {
    std::size_t used = 0;
    unsigned long long value = 0;
    try {
      value = std::stoull(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size() || value > (std::size_t{1} << 32)) fail(line, "bad point count '" + text + "'");
    return static_cast<std::size_t>(value);
  };
  std::string line;
  std::size_t line_number = 0;
  std::size_t count = 0;
  bool have_count = false;
  bool fields_ok = false;
  std::getline(in, line);
  ++line_number;
  const bool ply = line == "ply";
  if (!ply && line.rfind("# .PCD", 0) != 0 && line.rfind("VERSION", 0) != 0) fail(1, "not a PCD or PLY file");
  if (line.rfind("VERSION", 0) == 0) in.seekg(0);
  line_number = ply ? 1 : 0;
  std::string properties;
  while (std::getline(in, line)) {
    ++line_number;
    if (ply) {
      if (line == "end_header") break;
      if (line.rfind("format ", 0) == 0 && line != "format binary_little_endian 1.0") fail(line_number, "format must be binary_little_endian 1.0");
      if (line.rfind("element vertex ", 0) == 0) {
        count = parse_count(line.substr(15), line_number);
        have_count = true;
      }
      if (line.rfind("property ", 0) == 0) properties += line + "\n";
    } else {
      if (line.rfind("FIELDS", 0) == 0) {
        if (line != kPcdFields) fail(line_number, "fields are not those of a saloam map: '" + line + "'");
        fields_ok = true;
      }
      if (line.rfind("POINTS ", 0) == 0) {
        count = parse_count(line.substr(7), line_number);
        have_count = true;
      }
      if (line.rfind("DATA", 0) == 0) {
        if (line != "DATA binary") fail(line_number, "only DATA binary is read");
        break;
      }
    }
  }
  if (ply) fields_ok = properties == kPlyProperties;
  if (!fields_ok) fail(line_number, "fields are not those of a saloam map");
  if (!have_count) fail(line_number, "no point count in the header");
  std::vector<char> data(count * kRecordBytes);
  in.read(data.data(), static_cast<std::streamsize>(data.size()));
  if (static_cast<std::size_t>(in.gcount()) != data.size()) {
    throw MapFileError(path.string() + ": truncated: " + std::to_string(count) + " points announced, " +
                       std::to_string(in.gcount() / static_cast<std::streamsize>(kRecordBytes)) + " present");
  }
  std::vector<ExportedPoint> points(count);
  for (std::size_t i = 0; i < count; ++i) points[i] = decode(data.data() + i * kRecordBytes);
  return points;
}

}  // namespace saloam::map
