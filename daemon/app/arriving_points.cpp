#include "daemon/app/arriving_points.hpp"

#include <algorithm>
#include <bit>
#include <utility>

namespace saloam::app {
namespace {
// Pieces of two scans at most wait (the labeller takes each at once unless busy with a scan).
std::size_t ring_size(std::size_t per_scan) { return std::bit_ceil(std::max<std::size_t>(2 * per_scan, 2)); }
}  // namespace

ArrivingPoints::ArrivingPoints(std::vector<std::uint32_t> hand_over_at_cdeg, std::size_t reserve_points)
    : hand_over_at_cdeg_(std::move(hand_over_at_cdeg)),
      pieces_(ring_size(hand_over_at_cdeg_.size()), ring::FullPolicy::kDropNewest),
      spares_(2 * ring_size(hand_over_at_cdeg_.size()), ring::FullPolicy::kDropNewest) {
  if (!enabled()) return;
  // A piece holds the firings between two hand-over azimuths: room for the widest such arc of
  // a full scan, and 10 % more. One buffer for the piece being filled, one on its way and one
  // being read: the decoder's thread then allocates only when the labeller falls behind.
  std::uint32_t widest_cdeg = 0, previous = 0;
  for (std::uint32_t at : hand_over_at_cdeg_) {
    widest_cdeg = std::max(widest_cdeg, at - previous);
    previous = at;
  }
  const auto piece_points = static_cast<std::size_t>(1.1 * static_cast<double>(reserve_points) * widest_cdeg / kFullTurnCdeg);
  for (int k = 0; k < 3; ++k) {
    std::vector<LidarPoint> points(piece_points);
    points.clear();  // the capacity, touched
    spares_.try_push(std::move(points));
  }
}

bool ArrivingPoints::after_packet(const Scan& open) {
  if (!enabled() || open.points.empty()) return false;
  if (open.sequence != open_sequence_) {
    open_sequence_ = open.sequence;
    sent_points_ = 0;
    next_ = 0;
  }
  if (next_ == hand_over_at_cdeg_.size()) return false;
  const std::uint32_t turned_cdeg = azimuth_from_start_cdeg(open, open.points.size() - 1);
  if (turned_cdeg < hand_over_at_cdeg_[next_]) return false;
  while (next_ < hand_over_at_cdeg_.size() && turned_cdeg >= hand_over_at_cdeg_[next_]) ++next_;
  if (piece_.points.capacity() == 0) spares_.try_pop(piece_.points);
  piece_.sequence = open.sequence;
  piece_.first_index = static_cast<std::uint32_t>(sent_points_);
  piece_.points.assign(open.points.begin() + static_cast<std::ptrdiff_t>(sent_points_), open.points.end());
  sent_points_ = open.points.size();
  if (pieces_.try_push(std::move(piece_)) == ring::PushResult::kRefused) {
    lost_.store(lost_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    return false;  // piece_ keeps its buffer for the next one
  }
  piece_ = ScanPiece{};
  handed_.store(handed_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  return true;
}

bool ArrivingPoints::take(Scan& arrived) {
  if (!pieces_.try_pop(taken_)) return false;
  if (taken_.first_index == 0) {
    arrived.sequence = taken_.sequence;
    arrived.points.clear();
    arrived_whole_ = true;
  } else if (taken_.sequence != arrived.sequence || taken_.first_index != arrived.points.size()) {
    arrived_whole_ = false;  // a piece of this scan was lost: the rest of it waits for its end
  }
  if (arrived_whole_) arrived.points.insert(arrived.points.end(), taken_.points.begin(), taken_.points.end());
  taken_.points.clear();
  spares_.try_push(std::move(taken_.points));
  taken_.points = {};
  return arrived_whole_;
}

}  // namespace saloam::app
