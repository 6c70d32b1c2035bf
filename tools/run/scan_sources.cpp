#include "tools/run/scan_sources.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "core/kitti/kitti_scan.hpp"
#include "core/trajectory/kitti_io.hpp"
#include "drivers/velodyne/calibration.hpp"
#include "drivers/velodyne/model.hpp"

namespace saloam::run {
namespace {

std::unique_ptr<semantic::SidecarLabels> open_sidecar(const std::filesystem::path& path, std::uint16_t cut_azimuth_cdeg) {
  if (path.empty()) return nullptr;
  auto labels = std::make_unique<semantic::SidecarLabels>(path);
  if (labels->header().cut_azimuth_cdeg != cut_azimuth_cdeg) {
    throw std::runtime_error(fmt::format("{}: written for scans cut at {} (0.01 deg), the assembler cuts at {}",
                                         path.string(), labels->header().cut_azimuth_cdeg, cut_azimuth_cdeg));
  }
  return labels;
}

}  // namespace

KittiSequence::KittiSequence(const std::filesystem::path& dir, KittiLabels labels, std::size_t first, std::size_t count)
    : dir_(dir), labels_(labels), first_(first), label_files_(dir) {
  const auto velodyne = dir / "velodyne";
  if (!std::filesystem::is_directory(velodyne)) {
    throw std::runtime_error(dir.string() + ": no velodyne/ folder (expected a KITTI sequence folder)");
  }
  std::vector<std::filesystem::path> all;
  for (const auto& entry : std::filesystem::directory_iterator(velodyne)) {
    if (entry.path().extension() == ".bin") all.push_back(entry.path());
  }
  std::sort(all.begin(), all.end());
  if (all.empty()) throw std::runtime_error(velodyne.string() + ": no .bin scans");
  if (first >= all.size()) {
    throw std::runtime_error(fmt::format("{}: --first {} but the sequence has {} scans", dir.string(), first, all.size()));
  }
  const std::size_t end = count == 0 ? all.size() : std::min(all.size(), first + count);
  bins_.assign(all.begin() + static_cast<std::ptrdiff_t>(first), all.begin() + static_cast<std::ptrdiff_t>(end));
  const auto times = dir / "times.txt";
  std::vector<std::int64_t> stamps;
  if (std::filesystem::exists(times)) {
    stamps = trajectory::read_kitti_times(times);  // strictly increasing, or an error naming the line
    if (stamps.size() < end) {
      throw std::runtime_error(fmt::format("{}: {} stamps for {} scans", times.string(), stamps.size(), all.size()));
    }
    have_times_ = true;
  }
  for (std::size_t i = first; i < end; ++i) {
    stamps_ns_.push_back(have_times_ ? stamps[i] : static_cast<std::int64_t>(i) * 100'000'000);
  }
  if (labels_ == KittiLabels::kGroundTruth && !std::filesystem::is_directory(dir / "labels")) {
    throw std::runtime_error(dir.string() + ": --labels gt but there is no labels/ folder");
  }
  // Before any scan runs: a sequence labelled only in part would otherwise stop at its first
  // unlabelled scan, with the run's work up to there lost.
  if (labels_ == KittiLabels::kGroundTruth) {
    std::size_t missing = 0;
    std::filesystem::path first_missing;
    for (std::size_t i = first; i < end; ++i) {
      const std::filesystem::path file = label_files_.file_for(i);
      if (std::filesystem::exists(file)) continue;
      if (missing++ == 0) first_missing = file;
    }
    if (missing > 0) {
      throw std::runtime_error(fmt::format(
          "{}: {} of the {} scans have no label file, the first {} (--labels gt needs one per scan: "
          "--labels rules or none, or --first/--count to run the labelled ones)",
          dir.string(), missing, end - first, first_missing.string()));
    }
  }
}

bool KittiSequence::next(pipeline::ScanInput& input) {
  if (next_ >= bins_.size()) return false;
  const std::filesystem::path& bin = bins_[next_];
  input.scan = kitti::to_scan(kitti::read_velodyne_bin(bin), first_ + next_);
  input.scan.device_stamp_ns = stamps_ns_[next_];
  input.scan.host_last_packet_ns = stamps_ns_[next_];
  input.labels.clear();
  input.truth_labels.clear();
  input.label_kind = preprocess::LabelKind::kNone;
  if (labels_ == KittiLabels::kGroundTruth) {
    try {
      label_files_.label(input.scan, scan_labels_);
    } catch (const semantic::LabelSourceError& e) {
      throw std::runtime_error(std::string(e.what()) + " (--labels gt needs one per scan)");
    }
    input.labels.swap(scan_labels_.words);
    input.truth_labels = input.labels;
    input.label_kind = preprocess::LabelKind::kWithMotion;
  } else if (std::filesystem::exists(label_files_.file_for(input.scan.sequence))) {
    label_files_.label(input.scan, scan_labels_);
    input.truth_labels.swap(scan_labels_.words);
  }
  ++next_;
  return true;
}

std::string KittiSequence::describe() const {
  return fmt::format("KITTI sequence {} (scans {}..{}, {}, {})", dir_.string(), first_, first_ + bins_.size() - 1,
                     labels_ == KittiLabels::kGroundTruth ? "ground-truth labels" : "no precomputed labels",
                     have_times_ ? "times.txt" : "stamps 0.1 s apart");
}

PcapScans::PcapScans(const PcapScansConfig& config)
    : config_(config),
      decoder_(velodyne::parse_model(config.model), velodyne::parse_return_mode(config.return_mode),
               velodyne::load_calibration(config.calibration)),
      pcap_(
          [&config] {
            source::PcapSourceConfig pcap_config;
            pcap_config.path = config.pcap;
            pcap_config.destination_port = config.port;
            return pcap_config;
          }(),
          counters_),
      assembler_(config.assembler, [this](Scan&& scan) { ready_.push_back(std::move(scan)); }),
      labels_(open_sidecar(config.labels, config.assembler.cut_azimuth_cdeg)),
      truth_(config.truth == config.labels ? nullptr : open_sidecar(config.truth, config.assembler.cut_azimuth_cdeg)) {}

bool PcapScans::next(pipeline::ScanInput& input) {
  for (;;) {
    if (config_.count != 0 && delivered_ >= config_.count) return false;
    while (ready_.empty() && !finished_) {
      if (pcap_.read(packet_, std::chrono::milliseconds(100)) == source::ReadResult::kPacket) {
        if (decoder_.decode(packet_, decoded_, counters_) == velodyne::PacketStatus::kAccepted) {
          assembler_.push(decoded_, counters_);
        }
      } else {
        assembler_.finish();
        finished_ = true;
      }
    }
    if (ready_.empty()) return false;
    Scan scan = std::move(ready_.front());
    ready_.pop_front();
    if (skipped_ < config_.first) {
      ++skipped_;  // the sidecars pass over its record when the next scan asks for its own
      continue;
    }
    input.labels.clear();
    input.truth_labels.clear();
    input.label_kind = preprocess::LabelKind::kNone;
    if (labels_) {
      labels_->label(scan, scan_labels_);
      input.labels.swap(scan_labels_.words);
      input.label_kind = preprocess::LabelKind::kWithMotion;  // ground truth carries motion
      if (config_.truth == config_.labels) input.truth_labels = input.labels;
    }
    if (truth_) {
      truth_->label(scan, scan_labels_);
      input.truth_labels.swap(scan_labels_.words);
    }
    assembler_.recycle(std::move(input.scan.points));  // the pipeline handed it back
    input.scan = std::move(scan);
    ++delivered_;
    return true;
  }
}

std::string PcapScans::describe() const {
  return fmt::format("capture {} ({}, {}){}{}", config_.pcap.string(), config_.model,
                     config_.calibration.filename().string(),
                     config_.labels.empty() ? "" : ", labels from " + config_.labels.filename().string(),
                     config_.truth.empty() ? "" : ", ground truth from " + config_.truth.filename().string());
}

std::string PcapScans::warning() const {
  const std::string& cut_short = pcap_.stats().cut_short;
  if (cut_short.empty()) return {};
  return fmt::format("{}: the capture is cut short at {}; nothing after it can be read, the scans before it were run",
                     config_.pcap.string(), cut_short);
}

std::string PcapScans::why_no_scans() const {
  return velodyne::wrong_model_hint(counters_, velodyne::parse_model(config_.model), "--model");
}

}  // namespace saloam::run
