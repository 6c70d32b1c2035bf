#pragma once
// The rule-based labeller run on parts of a scan while the rest of it still arrives. A part is
// an arc of azimuth counted from the scan's first firing (its core); it is labelled with the
// returns of a wider arc (its context: the core and a margin either side), and its core keeps
// those labels. In real time the parts before the last are labelled while the sensor sweeps
// the rest of the revolution, so the pose waits only for the last part (a fraction of the scan)
// instead of the whole. The labels differ from the whole scan's only where a segment reaches
// past a context's edge.

#include <cstdint>
#include <string_view>
#include <vector>

#include "core/labeller/labeller.hpp"
#include "core/scan/scan.hpp"
#include "core/semantic/semantic_class.hpp"

namespace saloam::labeller {

struct SectorConfig {
  /// Where each part's core ends, degrees of azimuth from the scan's first firing, increasing;
  /// the last part's core runs to the end of the scan. Empty: the whole scan in one part.
  std::vector<float> core_ends_deg;
  float margin_deg = 20.0F;  ///< context either side of a core
};

/// "150 310" -> {150, 310}; "" -> {} (the whole scan). Throws std::invalid_argument saying what
/// is wrong (not a number, not increasing within (0, 360) degrees).
std::vector<float> parse_core_ends_deg(std::string_view text);
/// Throws std::invalid_argument when the core ends or the margin are out of range.
void check(const SectorConfig& sectors);

class SectorLabelling {
 public:
  SectorLabelling(const LabellerConfig& labeller, SectorConfig sectors);

  /// A new scan: no part labelled yet.
  void start();
  /// Labels the parts whose context lies within `scan`'s first `arrived` points (the decoder's
  /// order: a prefix of a scan still being assembled); returns how many parts are now done.
  std::size_t label_arrived(const Scan& scan, std::size_t arrived);
  /// Labels the parts not yet done on the complete `scan`, then every point's label into `out`.
  void finish(const Scan& scan, std::vector<semantic::LabelWord>& out);
  /// start(), then finish(): the whole scan at once.
  void label(const Scan& scan, std::vector<semantic::LabelWord>& out);

  std::size_t part_count() const { return core_end_cdeg_.size(); }
  /// Azimuths from a scan's first firing (0.01 deg) past which a part before the last can be
  /// labelled: where handing over the scan's points so far is worth it.
  std::vector<std::uint32_t> ready_at_cdeg() const;
  const RuleBasedLabeller& labeller() const { return labeller_; }
  /// The labeller's time per stage over every part of the last scan (since start()).
  const LabellerTimings& timings() const { return timings_; }
  /// Parts labelled in the last finish() (those not done while the scan arrived).
  std::size_t parts_at_finish() const { return parts_at_finish_; }

 private:
  void label_part(const Scan& scan, std::size_t part, std::size_t arrived);

  RuleBasedLabeller labeller_;
  std::vector<std::uint32_t> core_end_cdeg_;  // per part; the last is 36000
  std::uint32_t margin_cdeg_ = 0;
  std::size_t done_ = 0;         // parts labelled, in order
  std::size_t parts_at_finish_ = 0;
  std::uint16_t next_instance_ = 1;  // instance ids stay distinct across parts
  Scan part_scan_;
  std::vector<std::uint32_t> part_index_;  // scan index of part_scan_'s point k
  std::vector<semantic::LabelWord> part_labels_;
  std::vector<std::uint8_t> road_seeds_;  // per point of part_scan_: road in an earlier part
  std::vector<semantic::LabelWord> labels_;  // the scan's, filled part by part
  LabellerTimings timings_;
};

}  // namespace saloam::labeller
