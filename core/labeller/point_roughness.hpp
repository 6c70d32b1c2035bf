#pragma once
// Per-point roughness along the ring: the distance of a return from the chord through the
// returns `chord_step` places before and after it on the same ring, averaged over a few
// neighbours. Along one laser a wall or a car body stays within the range noise (about 1 cm);
// leaves scatter several centimetres. Across rings the lasers' calibration offsets dominate, so
// only the ring direction is used.

#include <cstdint>
#include <span>
#include <vector>

#include "core/range_image/range_image.hpp"

namespace saloam::labeller {

struct RoughnessConfig {
  int chord_step = 3;            ///< chord from the return this many places before to as many after
  int smooth_half_width = 2;     ///< average over this many valid neighbours each side along the ring
  float max_chord_m = 1.0F;      ///< longer chords (sparse, far or broken surfaces) give no value
  int max_column_gap = 12;       ///< chord ends at most this many columns away
};

inline constexpr float kNoRoughness = -1.0F;

/// roughness[i] in metres for the points of rows [row_begin, row_end) that have a valid chord.
/// `roughness` holds an entry per point, filled with kNoRoughness by the caller: points without
/// a valid chord, and other rows, are left alone (rings are independent, so two threads may
/// each take some rows). Points with group[i] == 0 are skipped; the chord ends of a point must
/// be of its group (ground and objects apart).
void compute_roughness(const range_image::RangeImage& image, std::span<const std::uint8_t> group,
                       const RoughnessConfig& config, int row_begin, int row_end, std::span<float> roughness);

}  // namespace saloam::labeller
