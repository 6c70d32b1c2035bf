#pragma once
// Where saloam-run's scans come from: a KITTI / SemanticKITTI sequence folder, or a Velodyne
// capture through the decoder and the scan assembler. Each scan comes with its labels (and the
// ground truth, when there is any, for ghost counts).

#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/pipeline/pipeline.hpp"
#include "drivers/source/pcap_source.hpp"
#include "drivers/velodyne/decoder.hpp"
#include "drivers/velodyne/packet_counters.hpp"
#include "drivers/velodyne/scan_assembler.hpp"
#include "core/semantic/precomputed_labels.hpp"

namespace saloam::run {

class ScanSource {
 public:
  virtual ~ScanSource() = default;
  /// The next scan into `input` (its buffers are reused); false at the end. Throws with a
  /// message naming the file on bad input.
  virtual bool next(pipeline::ScanInput& input) = 0;
  /// Scans to expect, 0 if unknown (for the progress line).
  virtual std::size_t expected_scans() const = 0;
  virtual std::string describe() const = 0;
  /// At the end: what the user must know about the input (a capture cut short), or empty.
  virtual std::string warning() const { return {}; }
  /// When the input gave no scan: why, if the source can tell (another sensor's packets), or empty.
  virtual std::string why_no_scans() const { return {}; }
};

enum class KittiLabels { kGroundTruth, kNone };

/// A KITTI odometry sequence folder: velodyne/NNNNNN.bin, optional labels/NNNNNN.label
/// (SemanticKITTI ground truth, which carries motion), optional times.txt (else 0.1 s apart).
/// With kNone the scans go without labels (the pipeline's label source, if any, labels them);
/// the ground truth still serves for ghost counts where a scan has its label file.
class KittiSequence final : public ScanSource {
 public:
  KittiSequence(const std::filesystem::path& dir, KittiLabels labels, std::size_t first, std::size_t count);
  bool next(pipeline::ScanInput& input) override;
  std::size_t expected_scans() const override { return bins_.size(); }
  std::string describe() const override;
  /// Stamp of each scan that will be read, ns (times.txt, or 100 ms steps).
  const std::vector<std::int64_t>& stamps_ns() const { return stamps_ns_; }

 private:
  std::filesystem::path dir_;
  KittiLabels labels_;
  std::vector<std::filesystem::path> bins_;  // the frames to read, in order
  std::vector<std::int64_t> stamps_ns_;
  std::size_t first_ = 0;
  std::size_t next_ = 0;
  bool have_times_ = false;
  semantic::KittiLabelFiles label_files_;
  semantic::ScanLabels scan_labels_;
};

struct PcapScansConfig {
  std::filesystem::path pcap;
  std::filesystem::path calibration;
  std::string model;
  std::string return_mode = "strongest";
  std::uint16_t port = velodyne::kDefaultDataPort;
  velodyne::ScanAssemblerConfig assembler;
  std::size_t first = 0;  ///< scans to skip
  std::size_t count = 0;  ///< scans to read, 0 = all
  /// Label sidecar (docs/label-sidecar.md) whose labels the pipeline uses (they carry motion);
  /// empty: the scans go without labels.
  std::filesystem::path labels;
  /// Label sidecar used only as ground truth (ghost counts); empty: none.
  std::filesystem::path truth;
};

/// A capture through our decoder and scan assembler (whole revolutions only), with labels and
/// ground truth from label sidecars when given (aligned scan by scan and point by point).
class PcapScans final : public ScanSource {
 public:
  explicit PcapScans(const PcapScansConfig& config);
  bool next(pipeline::ScanInput& input) override;
  std::size_t expected_scans() const override { return 0; }
  std::string describe() const override;
  std::string warning() const override;
  std::string why_no_scans() const override;
  const velodyne::PacketCounters& counters() const { return counters_; }

 private:
  PcapScansConfig config_;
  velodyne::PacketCounters counters_;
  velodyne::Decoder decoder_;
  source::PcapSource pcap_;
  std::deque<Scan> ready_;
  velodyne::ScanAssembler assembler_;
  velodyne::RawPacket packet_;
  velodyne::DecodedPacket decoded_;
  bool finished_ = false;
  std::size_t skipped_ = 0;
  std::size_t delivered_ = 0;
  std::unique_ptr<semantic::SidecarLabels> labels_;
  std::unique_ptr<semantic::SidecarLabels> truth_;
  semantic::ScanLabels scan_labels_;
};

}  // namespace saloam::run
