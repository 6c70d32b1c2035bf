#pragma once
// The two inputs of saloam-label: KITTI .bin scans, and pcaps decoded with the Velodyne driver.

#include <cstdint>
#include <string>
#include <vector>

#include "core/labeller/labeller.hpp"

namespace saloam::label_tool {

struct KittiOptions {
  std::vector<std::string> bins;
  std::vector<std::string> truths;  ///< empty, or one .label per bin
  std::string out;                  ///< .label file (one scan) or directory
  bool per_scan = false;
  bool confusion = false;
};

struct PcapOptions {
  std::string pcap;
  std::string model;                ///< velodyne::parse_model
  std::string calibration;          ///< ROS YAML or db.xml
  std::string return_mode = "strongest";
  std::uint16_t port = 2368;
  std::uint16_t cut_azimuth_cdeg = 18000;
  std::string truth_sidecar;        ///< label sidecar to score against; empty = none
  std::string parts_deg;            ///< labeller::parse_core_ends_deg; empty = the whole scan
  float part_margin_deg = 20.0F;
  std::string out;                  ///< directory: NNNNNN.label per scan
  bool per_scan = false;
  bool confusion = false;
};

/// Both return the process exit code; they throw std::exception with a clear message on bad input.
int run_kitti(const KittiOptions& options, const labeller::LabellerConfig& config);
int run_pcap(const PcapOptions& options, const labeller::LabellerConfig& config);

}  // namespace saloam::label_tool
