#pragma once
// Label sources that read labels computed elsewhere: SemanticKITTI .label files, and the
// label sidecar of simulated or converted captures. Both carry motion (ids 252-259).

#include <filesystem>
#include <optional>

#include "core/semantic/label_sidecar.hpp"
#include "core/semantic/label_source.hpp"

namespace saloam::semantic {

/// SemanticKITTI ground truth: `<sequence_dir>/labels/NNNNNN.label` for the scan with
/// sequence number NNNNNN - index_offset. A missing file or a label count other than the
/// scan's point count throws, naming the scan and the file.
class KittiLabelFiles final : public LabelSource {
 public:
  explicit KittiLabelFiles(std::filesystem::path sequence_dir, std::uint64_t index_offset = 0);
  void label(const Scan& scan, ScanLabels& out) override;
  std::string_view name() const override { return "kitti-label-files"; }
  /// The file that holds the labels of scan `sequence`.
  std::filesystem::path file_for(std::uint64_t sequence) const;

 private:
  std::filesystem::path labels_dir_;
  std::uint64_t index_offset_ = 0;
};

/// A label sidecar, read scan by scan. Scans are matched by sequence number: records of scans
/// the pipeline skipped are passed over, a scan without a record throws, and so does a record
/// whose label count differs from the scan's point count.
class SidecarLabels final : public LabelSource {
 public:
  explicit SidecarLabels(const std::filesystem::path& path);
  void label(const Scan& scan, ScanLabels& out) override;
  std::string_view name() const override { return "sidecar"; }
  const SidecarHeader& header() const { return reader_.header(); }

 private:
  LabelSidecarReader reader_;
  SidecarScan record_;
  bool have_record_ = false;  ///< record_ was read but not used yet
};

}  // namespace saloam::semantic
