#include "core/labeller/point_roughness.hpp"

#include <algorithm>
#include <cmath>

namespace saloam::labeller {

void compute_roughness(const range_image::RangeImage& image, std::span<const std::uint8_t> group,
                       const RoughnessConfig& config, int row_begin, int row_end, std::span<float> roughness) {
  const std::span<float> raw = roughness;  // first the chord distances, then smoothed in place per ring
  const auto order = image.order();
  const float max_chord2 = config.max_chord_m * config.max_chord_m;
  const int columns = image.columns();
  const auto step = static_cast<std::uint32_t>(config.chord_step);
  std::vector<float> ring_values, padded;
  for (int r = row_begin; r < row_end; ++r) {
    const std::uint32_t begin = image.row_begin(r);
    const std::uint32_t length = image.row_end(r) - begin;
    if (length < 2 * step + 1) continue;
    ring_values.assign(length, kNoRoughness);
    for (std::uint32_t k = 0; k < length; ++k) {
      const std::uint32_t i = order[begin + k];
      const std::uint8_t g = group[i];
      if (g == 0) continue;
      const std::uint32_t a = order[image.along_ring(r, begin + k, -static_cast<int>(step))];
      const std::uint32_t b = order[image.along_ring(r, begin + k, static_cast<int>(step))];
      if (group[a] != g || group[b] != g) continue;
      int gap = static_cast<int>(image.column(b)) - static_cast<int>(image.column(a));
      if (gap < 0) gap += columns;
      if (gap > config.max_column_gap) continue;
      const float dx = image.x(b) - image.x(a), dy = image.y(b) - image.y(a), dz = image.z(b) - image.z(a);
      const float chord2 = dx * dx + dy * dy + dz * dz;
      if (chord2 > max_chord2 || chord2 < 1e-8F) continue;
      // Distance of p from the line a-b: |(p - a) x (b - a)| / |b - a|.
      const float px = image.x(i) - image.x(a), py = image.y(i) - image.y(a), pz = image.z(i) - image.z(a);
      const float cx = py * dz - pz * dy, cy = pz * dx - px * dz, cz = px * dy - py * dx;
      ring_values[k] = std::sqrt((cx * cx + cy * cy + cz * cz) / chord2);
    }
    // Average the valid values within smooth_half_width places along the ring: a running sum
    // over the ring padded circularly at both ends.
    const auto h = static_cast<std::uint32_t>(std::min<int>(config.smooth_half_width, static_cast<int>(length) / 2));
    padded.resize(length + 2 * h);
    for (std::uint32_t q = 0; q < h; ++q) {
      padded[q] = ring_values[length - h + q];
      padded[length + h + q] = ring_values[q];
    }
    std::copy(ring_values.begin(), ring_values.end(), padded.begin() + h);
    double sum = 0.0;  // double: adding and removing the same values leaves no drift worth a digit
    int count = 0;
    const auto add = [&](float v, int sign) {
      if (v >= 0.0F) {
        sum += sign * static_cast<double>(v);
        count += sign;
      }
    };
    for (std::uint32_t q = 0; q < 2 * h; ++q) add(padded[q], 1);
    for (std::uint32_t k = 0; k < length; ++k) {
      add(padded[k + 2 * h], 1);  // window [k, k + 2h] of padded = ring places k - h .. k + h
      if (ring_values[k] >= 0.0F) raw[order[begin + k]] = static_cast<float>(sum / count);
      add(padded[k], -1);
    }
  }
}

}  // namespace saloam::labeller
