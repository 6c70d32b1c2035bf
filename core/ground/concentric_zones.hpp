#pragma once
// The concentric zone model (Lim et al., Patchwork): the plane around the sensor is split into
// zones of rings of sectors, small bins near the sensor where points are dense and larger ones
// far away, so that every bin holds enough points for a local plane.

#include <array>
#include <cstdint>
#include <vector>

namespace saloam::ground {

inline constexpr int kZoneCount = 4;

struct ZoneLayout {
  float min_range_m = 2.7F;                        ///< inner edge of zone 0
  float max_range_m = 80.0F;                       ///< outer edge of the last zone
  std::array<int, kZoneCount> rings{2, 4, 4, 4};   ///< rings per zone
  std::array<int, kZoneCount> sectors{16, 32, 54, 32};  ///< sectors per zone
};

/// Address of one bin.
struct Bin {
  int zone = 0;
  int ring = 0;          ///< within the zone
  int sector = 0;
  int concentric = 0;    ///< ring counted over all zones, 0 = innermost
  float inner_m = 0.0F;  ///< radial extent
  float outer_m = 0.0F;
};

class ConcentricZones {
 public:
  /// Zone edges as in Patchwork: min, (7 min + max) / 8, (3 min + max) / 4, (min + max) / 2, max.
  explicit ConcentricZones(const ZoneLayout& layout);

  int bin_count() const { return static_cast<int>(bins_.size()); }
  int concentric_ring_count() const { return static_cast<int>(ring_first_bin_.size()); }
  const Bin& bin(int b) const { return bins_[static_cast<std::size_t>(b)]; }
  /// Bin of a point at horizontal range r and azimuth a in [0, 2 pi); -1 outside the zones.
  int bin_of(float range_xy_m, float azimuth_rad) const;
  /// First bin of concentric ring k; the ring's bins are consecutive, in sector order.
  int ring_first_bin(int k) const { return ring_first_bin_[static_cast<std::size_t>(k)]; }
  int ring_sectors(int k) const;
  /// The bin of ring k - 1 that covers the middle azimuth of bin b; -1 for the innermost ring.
  int inner_neighbour(int b) const;

 private:
  ZoneLayout layout_;
  std::array<float, kZoneCount + 1> edges_{};
  std::array<float, kZoneCount> ring_width_{};
  std::array<int, kZoneCount> zone_first_bin_{};
  std::vector<Bin> bins_;
  std::vector<int> ring_first_bin_;
};

}  // namespace saloam::ground
