#pragma once
// The label sidecar: ground-truth label words written next to a simulated or converted pcap,
// aligned with the scans the decoder produces from it.
//
// Binary, little-endian. Header (32 bytes): char magic[8] = "SALOAMLB"; u32 version = 1;
// u32 header_bytes = 32; i32 cut_azimuth_cdeg; u32 flags (bit 0: dual return); u64 reserved.
// Then per scan, in order: u32 scan_sequence; u32 point_count; point_count u32 label words,
// one per decoded point in the decoder's output order.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <span>
#include <stdexcept>
#include <vector>

#include "core/semantic/semantic_class.hpp"

namespace saloam::semantic {

/// Raised for unreadable, malformed or truncated sidecars; the message names the file and
/// the scan or byte offset.
class LabelSidecarError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::uint32_t kSidecarVersion = 1;
inline constexpr std::uint32_t kSidecarHeaderBytes = 32;
inline constexpr std::uint32_t kSidecarFlagDualReturn = 1u << 0;

struct SidecarHeader {
  std::int32_t cut_azimuth_cdeg = 0;  ///< azimuth at which the scans were cut, 0.01 deg
  std::uint32_t flags = 0;            ///< kSidecarFlag*
};

/// One scan's record.
struct SidecarScan {
  std::uint32_t scan_sequence = 0;
  std::vector<LabelWord> labels;
};

/// Streaming reader: the header on construction, then one scan per next().
class LabelSidecarReader {
 public:
  /// Opens the file and checks magic, version and header size.
  explicit LabelSidecarReader(const std::filesystem::path& path);

  const SidecarHeader& header() const { return header_; }
  const std::filesystem::path& path() const { return path_; }
  /// Reads the next scan into `out` (reusing its storage); false at the end of the file.
  /// A record cut short throws, naming the scan and the byte offset.
  bool next(SidecarScan& out);

 private:
  std::filesystem::path path_;
  std::ifstream in_;
  std::uint64_t offset_ = 0;      ///< bytes consumed so far
  std::uint64_t file_bytes_ = 0;
  SidecarHeader header_;
};

/// Writer (the simulator, kitti2pcap and tests): header on construction, then write() per scan.
class LabelSidecarWriter {
 public:
  LabelSidecarWriter(const std::filesystem::path& path, const SidecarHeader& header);
  void write(std::uint32_t scan_sequence, std::span<const LabelWord> labels);
  /// Flushes and closes; throws if any write failed. The destructor closes without throwing.
  void close();

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

}  // namespace saloam::semantic
