#include "core/labeller/sector_labelling.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace saloam::labeller {
namespace {
std::uint32_t to_cdeg(float deg) { return static_cast<std::uint32_t>(std::lround(static_cast<double>(deg) * 100.0)); }
}  // namespace

std::vector<float> parse_core_ends_deg(std::string_view text) {
  std::vector<float> ends;
  std::size_t pos = 0;
  while (pos < text.size()) {
    if (text[pos] == ' ' || text[pos] == ',') {
      ++pos;
      continue;
    }
    const std::size_t end = std::min(text.find_first_of(" ,", pos), text.size());
    const std::string word(text.substr(pos, end - pos));
    float value = 0.0F;
    const auto [ptr, error] = std::from_chars(word.data(), word.data() + word.size(), value);
    if (error != std::errc() || ptr != word.data() + word.size() || !std::isfinite(value)) {
      throw std::invalid_argument("'" + word + "' is not a number of degrees");
    }
    ends.push_back(value);
    pos = end;
  }
  check(SectorConfig{ends, 0.0F});
  return ends;
}

void check(const SectorConfig& sectors) {
  float previous = 0.0F;
  for (float end_deg : sectors.core_ends_deg) {
    if (!(end_deg > previous && end_deg < 360.0F) || to_cdeg(end_deg) <= to_cdeg(previous)) {
      throw std::invalid_argument("part ends must increase within (0, 360) degrees, 0.01 deg apart at least");
    }
    previous = end_deg;
  }
  if (!(sectors.margin_deg >= 0.0F && sectors.margin_deg < 180.0F)) {
    throw std::invalid_argument("the margin must be within [0, 180) degrees");
  }
}

SectorLabelling::SectorLabelling(const LabellerConfig& labeller, SectorConfig sectors)
    : labeller_(labeller), margin_cdeg_(0) {
  check(sectors);
  margin_cdeg_ = to_cdeg(sectors.margin_deg);
  for (float end_deg : sectors.core_ends_deg) core_end_cdeg_.push_back(to_cdeg(end_deg));
  core_end_cdeg_.push_back(kFullTurnCdeg);
}

void SectorLabelling::start() {
  done_ = 0;
  next_instance_ = 1;
  timings_ = {};
  labels_.clear();
}

std::vector<std::uint32_t> SectorLabelling::ready_at_cdeg() const {
  std::vector<std::uint32_t> at;
  for (std::size_t p = 0; p + 1 < part_count(); ++p) {
    if (core_end_cdeg_[p] + margin_cdeg_ < kFullTurnCdeg) at.push_back(core_end_cdeg_[p] + margin_cdeg_);
  }
  return at;
}

std::size_t SectorLabelling::label_arrived(const Scan& scan, std::size_t arrived) {
  // Parts before the last only: the last one's context wraps to the scan's end. A part is ready
  // once a firing past its context has arrived (azimuth grows along the decoder's order).
  while (done_ + 1 < part_count() && arrived > 0) {
    const std::uint32_t context_end = core_end_cdeg_[done_] + margin_cdeg_;
    if (context_end >= kFullTurnCdeg || azimuth_from_start_cdeg(scan, arrived - 1) < context_end) break;
    label_part(scan, done_, arrived);
    ++done_;
  }
  return done_;
}

void SectorLabelling::finish(const Scan& scan, std::vector<semantic::LabelWord>& out) {
  if (scan.points.empty()) {
    out.clear();
    return;
  }
  parts_at_finish_ = part_count() - done_;
  if (part_count() == 1) {  // the whole scan: no copy
    labeller_.label(scan, out);
    timings_ = labeller_.timings();
    done_ = 1;
    return;
  }
  for (; done_ < part_count(); ++done_) label_part(scan, done_, scan.points.size());
  // A point that came after its part was labelled (a packet out of azimuth order) has none.
  labels_.resize(scan.points.size(), semantic::make_label(semantic::kUnlabeled));
  out.assign(labels_.begin(), labels_.end());
}

void SectorLabelling::label(const Scan& scan, std::vector<semantic::LabelWord>& out) {
  start();
  finish(scan, out);
}

// Context [core begin - margin, core end + margin), without wrapping past the scan's first
// firing except for the last part, whose context takes the first margin of the scan too. So a
// part's context is the same whether it is labelled while the scan arrives or at its end.
void SectorLabelling::label_part(const Scan& scan, std::size_t part, std::size_t arrived) {
  const bool last = part + 1 == part_count();
  const std::uint32_t core_begin = part == 0 ? 0 : core_end_cdeg_[part - 1];
  const std::uint32_t core_end = core_end_cdeg_[part];
  const std::uint32_t context_begin = core_begin > margin_cdeg_ ? core_begin - margin_cdeg_ : 0;
  const std::uint32_t context_end = std::min(core_end + margin_cdeg_, kFullTurnCdeg);
  part_scan_.sequence = scan.sequence;
  part_scan_.device_stamp_ns = scan.device_stamp_ns;
  part_scan_.points.clear();
  part_index_.clear();
  road_seeds_.clear();
  labels_.resize(arrived, semantic::make_label(semantic::kUnlabeled));
  for (std::size_t j = 0; j < arrived; ++j) {
    const std::uint32_t offset = azimuth_from_start_cdeg(scan, j);
    if ((offset >= context_begin && offset < context_end) || (last && offset < margin_cdeg_)) {
      part_scan_.points.push_back(scan.points[j]);
      part_index_.push_back(static_cast<std::uint32_t>(j));
      // The road an earlier part found in this one's margins grows on into it: seeded only
      // ahead and behind, a part's road would otherwise stop at its edges.
      road_seeds_.push_back(semantic::semantic_id(labels_[j]) == semantic::kRoad ? 1 : 0);
    }
  }
  if (part_scan_.points.empty()) return;
  labeller_.label(part_scan_, part_labels_, road_seeds_);
  timings_ += labeller_.timings();
  // Instance ids (movable segments) numbered on from the previous part's.
  std::uint32_t top = 0;
  for (std::size_t k = 0; k < part_index_.size(); ++k) {
    const std::uint32_t j = part_index_[k];
    const std::uint32_t offset = azimuth_from_start_cdeg(scan, j);
    if (offset < core_begin || offset >= core_end) continue;
    const semantic::LabelWord word = part_labels_[k];
    const std::uint32_t instance = semantic::instance_id(word);
    if (instance == 0) {
      labels_[j] = word;
      continue;
    }
    const std::uint32_t renumbered = std::min<std::uint32_t>(next_instance_ + instance - 1, 0xFFFF);
    top = std::max(top, renumbered);
    labels_[j] = semantic::make_label(semantic::semantic_id(word), static_cast<std::uint16_t>(renumbered));
  }
  if (top > 0) next_instance_ = static_cast<std::uint16_t>(std::min<std::uint32_t>(top + 1, 0xFFFF));
}

}  // namespace saloam::labeller
