#include "core/ground/concentric_zones.hpp"

#include <algorithm>
#include <numbers>
#include <stdexcept>

namespace saloam::ground {
namespace {

constexpr float kTwoPi = 2.0F * std::numbers::pi_v<float>;

}  // namespace

ConcentricZones::ConcentricZones(const ZoneLayout& layout) : layout_(layout) {
  if (!(layout.min_range_m >= 0.0F && layout.max_range_m > layout.min_range_m)) {
    throw std::invalid_argument("ground zones: need 0 <= min_range_m < max_range_m");
  }
  for (int z = 0; z < kZoneCount; ++z) {
    if (layout.rings[z] < 1 || layout.sectors[z] < 1) {
      throw std::invalid_argument("ground zones: every zone needs at least one ring and one sector");
    }
  }
  const float lo = layout.min_range_m;
  const float hi = layout.max_range_m;
  edges_ = {lo, (7.0F * lo + hi) / 8.0F, (3.0F * lo + hi) / 4.0F, (lo + hi) / 2.0F, hi};
  int concentric = 0;
  for (int z = 0; z < kZoneCount; ++z) {
    ring_width_[z] = (edges_[z + 1] - edges_[z]) / static_cast<float>(layout.rings[z]);
    zone_first_bin_[z] = static_cast<int>(bins_.size());
    for (int r = 0; r < layout.rings[z]; ++r, ++concentric) {
      ring_first_bin_.push_back(static_cast<int>(bins_.size()));
      for (int s = 0; s < layout.sectors[z]; ++s) {
        Bin b;
        b.zone = z;
        b.ring = r;
        b.sector = s;
        b.concentric = concentric;
        b.inner_m = edges_[z] + ring_width_[z] * static_cast<float>(r);
        b.outer_m = b.inner_m + ring_width_[z];
        bins_.push_back(b);
      }
    }
  }
}

int ConcentricZones::bin_of(float range_xy_m, float azimuth_rad) const {
  if (!(range_xy_m > edges_[0] && range_xy_m <= edges_[kZoneCount])) return -1;
  int z = 0;
  while (z < kZoneCount - 1 && range_xy_m >= edges_[z + 1]) ++z;
  const int ring = std::min(static_cast<int>((range_xy_m - edges_[z]) / ring_width_[z]), layout_.rings[z] - 1);
  const int sectors = layout_.sectors[z];
  const int sector = std::clamp(static_cast<int>(azimuth_rad * (static_cast<float>(sectors) / kTwoPi)), 0, sectors - 1);
  return zone_first_bin_[z] + ring * sectors + sector;
}

int ConcentricZones::ring_sectors(int k) const { return layout_.sectors[bins_[ring_first_bin_[k]].zone]; }

int ConcentricZones::inner_neighbour(int b) const {
  const Bin& bin = bins_[static_cast<std::size_t>(b)];
  if (bin.concentric == 0) return -1;
  const int sectors = layout_.sectors[bin.zone];
  const float middle = (static_cast<float>(bin.sector) + 0.5F) / static_cast<float>(sectors);
  const int k = bin.concentric - 1;
  const int inner_sectors = ring_sectors(k);
  const int s = std::min(static_cast<int>(middle * static_cast<float>(inner_sectors)), inner_sectors - 1);
  return ring_first_bin_[static_cast<std::size_t>(k)] + s;
}

}  // namespace saloam::ground
