#pragma once
// The points of the scan being assembled, handed from the decoder to the labeller while the
// sensor sweeps the rest of the revolution, so that a labeller working in parts (labels.parts_deg)
// labels the parts that have arrived before the scan ends. The decoder copies the points added
// since its last hand-over each time the head passes one of the labeller's azimuths; the
// labeller appends them to its own copy of the scan so far. Neither side waits: a piece that
// finds the queue full is counted and lost, and the labeller then labels that scan's remaining
// parts at its end (the same labels, later).

#include <atomic>
#include <cstdint>
#include <vector>

#include "core/ring/spsc_ring.hpp"
#include "core/scan/scan.hpp"

namespace saloam::app {

/// Points [first_index, first_index + points.size()) of scan `sequence`.
struct ScanPiece {
  std::uint64_t sequence = 0;
  std::uint32_t first_index = 0;
  std::vector<LidarPoint> points;
};

class ArrivingPoints {
 public:
  /// `hand_over_at_cdeg`: azimuths past a scan's first firing (0.01 deg, increasing); empty:
  /// nothing is handed over. `reserve_points`: a full scan's points, for the piece buffers made
  /// here.
  ArrivingPoints(std::vector<std::uint32_t> hand_over_at_cdeg, std::size_t reserve_points);

  bool enabled() const { return !hand_over_at_cdeg_.empty(); }

  // The decoder's thread.
  /// After each packet: `open` is the scan being assembled. Hands over its new points when its
  /// latest firing has passed the next azimuth; returns true when it did (ring the labeller).
  bool after_packet(const Scan& open);

  // The labeller's thread.
  bool empty_approx() const { return pieces_.empty_approx(); }
  /// Takes the next piece into `arrived` (the scan so far: sequence and points); returns true
  /// when `arrived` grew and holds the first points of its scan without a gap (a lost piece
  /// leaves the rest of that scan out).
  bool take(Scan& arrived);

  std::uint64_t pieces_handed() const { return handed_.load(std::memory_order_relaxed); }
  std::uint64_t pieces_lost() const { return lost_.load(std::memory_order_relaxed); }

 private:
  std::vector<std::uint32_t> hand_over_at_cdeg_;
  ring::SpscRing<ScanPiece> pieces_;
  ring::SpscRing<std::vector<LidarPoint>> spares_;  // piece buffers back to the decoder
  // The decoder's side.
  std::uint64_t open_sequence_ = ~std::uint64_t{0};
  std::size_t sent_points_ = 0;
  std::size_t next_ = 0;  // index of the next azimuth to pass
  ScanPiece piece_;
  std::atomic<std::uint64_t> handed_{0};
  std::atomic<std::uint64_t> lost_{0};
  // The labeller's side.
  ScanPiece taken_;
  bool arrived_whole_ = false;  // `arrived` holds its scan's first points without a gap
};

}  // namespace saloam::app
