// Map export: PCD and PLY round trips with labels, and clear errors for bad files.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/map/map_export.hpp"

namespace saloam::map {
namespace {

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("saloam_test_map_export_" + std::to_string(::getpid()) + "_" + name);
}

CubeMap sample_map() {
  CubeMap map;
  std::vector<MapPoint> planes;
  std::vector<MapPoint> edges;
  for (int i = 0; i < 50; ++i) {
    MapPoint p;
    p.x_m = 1.5F * static_cast<float>(i) - 30.0F;
    p.y_m = 0.25F * static_cast<float>(i);
    p.z_m = -1.7F;
    p.label = semantic::make_label(semantic::kRoad);
    p.truth_label = i % 7 == 0 ? semantic::make_label(semantic::kMovingCar, 3) : p.label;
    p.group = semantic::LabelGroup::kGround;
    p.stability = 0.1F * static_cast<float>(i);
    planes.push_back(p);
    p.group = semantic::LabelGroup::kPoleLike;
    p.label = semantic::kPole;
    p.z_m = 2.0F;
    edges.push_back(p);
  }
  map.insert(FeatureKind::kPlane, planes, 0.0F, 3.0F);
  map.insert(FeatureKind::kEdge, edges, 0.0F, 3.0F);
  return map;
}

void expect_same(const std::vector<ExportedPoint>& a, const std::vector<ExportedPoint>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].point.x_m, b[i].point.x_m);
    EXPECT_EQ(a[i].point.y_m, b[i].point.y_m);
    EXPECT_EQ(a[i].point.z_m, b[i].point.z_m);
    EXPECT_EQ(a[i].point.label, b[i].point.label);
    EXPECT_EQ(a[i].point.truth_label, b[i].point.truth_label);
    EXPECT_EQ(a[i].point.stability, b[i].point.stability);
    EXPECT_EQ(a[i].point.observations, b[i].point.observations);
    EXPECT_EQ(a[i].point.group, b[i].point.group);
    EXPECT_EQ(a[i].kind, b[i].kind);
  }
}

TEST(MapExport, PcdAndPlyRoundTripWithLabels) {
  const CubeMap map = sample_map();
  const auto points = collect_points(map);
  ASSERT_EQ(points.size(), 100U);
  for (const MapFormat format : {MapFormat::kPcd, MapFormat::kPly}) {
    const auto path = temp_file(format == MapFormat::kPcd ? "map.pcd" : "map.ply");
    write_map(points, path, format);
    // Header and 28 bytes a point.
    const auto size = std::filesystem::file_size(path);
    EXPECT_GT(size, 100U * 28U);
    EXPECT_LT(size, 100U * 28U + 600U);
    expect_same(points, read_map(path));
    std::filesystem::remove(path);
  }
}

TEST(MapExport, PcdHeaderIsPclsLayout) {
  const auto path = temp_file("header.pcd");
  write_map(collect_points(sample_map()), path, MapFormat::kPcd);
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line) && lines.size() < 11) lines.push_back(line);
  ASSERT_EQ(lines.size(), 11U);
  EXPECT_EQ(lines[1], "VERSION 0.7");
  EXPECT_EQ(lines[3], "SIZE 4 4 4 4 4 4 2 1 1");
  EXPECT_EQ(lines[4], "TYPE F F F U U F U U U");
  EXPECT_EQ(lines[6], "WIDTH 100");
  EXPECT_EQ(lines[9], "POINTS 100");
  EXPECT_EQ(lines[10], "DATA binary");
  std::filesystem::remove(path);
}

TEST(MapExport, EmptyMapWritesAValidFile) {
  const auto path = temp_file("empty.ply");
  write_map({}, path, MapFormat::kPly);
  EXPECT_TRUE(read_map(path).empty());
  std::filesystem::remove(path);
}

TEST(MapExport, BadFilesAreRefusedNamingThePath) {
  const auto path = temp_file("bad.pcd");
  write_map(collect_points(sample_map()), path, MapFormat::kPcd);
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 30);
  try {
    read_map(path);
    FAIL() << "a truncated file was read";
  } catch (const MapFileError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos);
  }
  {
    std::ofstream out(path, std::ios::trunc);
    out << "hello\n";
  }
  EXPECT_THROW(read_map(path), MapFileError);
  {
    std::ofstream out(path, std::ios::trunc);
    out << "ply\nformat ascii 1.0\nelement vertex 1\nend_header\n";
  }
  EXPECT_THROW(read_map(path), MapFileError);
  {
    std::ofstream out(path, std::ios::trunc);
    out << "VERSION 0.7\nFIELDS x y z label truth_label stability observations group kind\nPOINTS many\nDATA binary\n";
  }
  EXPECT_THROW(read_map(path), MapFileError);
  std::filesystem::remove(path);
  EXPECT_THROW(read_map(path), MapFileError);
  EXPECT_THROW(write_map({}, "/nonexistent-dir/map.pcd", MapFormat::kPcd), MapFileError);
}

}  // namespace
}  // namespace saloam::map
