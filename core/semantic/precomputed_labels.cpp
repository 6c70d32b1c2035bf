#include "core/semantic/precomputed_labels.hpp"

#include <cstdio>
#include <string>

#include "core/kitti/kitti_scan.hpp"

namespace saloam::semantic {
namespace {

std::string scan_name(const Scan& scan) { return "scan " + std::to_string(scan.sequence); }

}  // namespace

KittiLabelFiles::KittiLabelFiles(std::filesystem::path sequence_dir, std::uint64_t index_offset)
    : labels_dir_(std::move(sequence_dir) / "labels"), index_offset_(index_offset) {}

std::filesystem::path KittiLabelFiles::file_for(std::uint64_t sequence) const {
  char name[32];
  std::snprintf(name, sizeof(name), "%06llu.label", static_cast<unsigned long long>(sequence - index_offset_));
  return labels_dir_ / name;
}

void KittiLabelFiles::label(const Scan& scan, ScanLabels& out) {
  if (scan.sequence < index_offset_) {
    throw LabelSourceError(scan_name(scan) + " precedes the first label file (index offset " +
                           std::to_string(index_offset_) + ")");
  }
  const auto path = file_for(scan.sequence);
  if (!std::filesystem::exists(path)) {
    throw LabelSourceError(scan_name(scan) + ": SemanticKITTI label file '" + path.string() + "' does not exist");
  }
  try {
    out.words = kitti::read_label_file(path, scan.points.size());
  } catch (const kitti::KittiFileError& e) {
    throw LabelSourceError(scan_name(scan) + ": " + e.what());
  }
  out.carries_motion = true;
}

SidecarLabels::SidecarLabels(const std::filesystem::path& path) : reader_(path) {}

void SidecarLabels::label(const Scan& scan, ScanLabels& out) {
  const std::string where = "label sidecar '" + reader_.path().string() + "'";
  while (true) {
    if (!have_record_) {
      try {
        have_record_ = reader_.next(record_);
      } catch (const LabelSidecarError& e) {
        throw LabelSourceError(scan_name(scan) + ": " + e.what());
      }
      if (!have_record_) throw LabelSourceError(scan_name(scan) + ": " + where + " ended before this scan");
    }
    if (record_.scan_sequence >= scan.sequence) break;
    have_record_ = false;  // a scan the pipeline skipped
  }
  if (record_.scan_sequence != scan.sequence) {
    throw LabelSourceError(scan_name(scan) + " has no record in " + where + " (the next record is scan " +
                           std::to_string(record_.scan_sequence) + ")");
  }
  if (record_.labels.size() != scan.points.size()) {
    throw LabelSourceError(scan_name(scan) + ": " + where + " has " + std::to_string(record_.labels.size()) +
                           " labels for " + std::to_string(scan.points.size()) + " points");
  }
  have_record_ = false;
  out.words.swap(record_.labels);
  out.carries_motion = true;
}

}  // namespace saloam::semantic
