#pragma once
// What saloam-listen prints and counts, shared by its UDP and candump modes: one line per
// pose or status, sequence/counter tracking, the TUM trajectory, the closing summary.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "core/pose/pose_estimate.hpp"

namespace saloam::listen {

/// Checks that counters advance by one modulo `modulo`; counts what does not.
class SequenceTracker {
 public:
  explicit SequenceTracker(std::uint64_t modulo) : modulo_(modulo) {}
  /// Returns the number of values skipped (0 in order); duplicates and steps back count
  /// as `out_of_order`.
  std::uint64_t observe(std::uint64_t value);
  [[nodiscard]] std::uint64_t lost() const { return lost_; }
  [[nodiscard]] std::uint64_t out_of_order() const { return out_of_order_; }

 private:
  std::uint64_t modulo_;
  std::optional<std::uint64_t> last_;
  std::uint64_t lost_ = 0;
  std::uint64_t out_of_order_ = 0;
};

struct Totals {
  std::uint64_t poses = 0;
  std::uint64_t status = 0;
  std::uint64_t crc_errors = 0;       ///< datagrams or frames whose CRC failed
  std::uint64_t malformed = 0;        ///< wrong size, magic, version, unparsable log lines
  std::uint64_t sequence_gaps = 0;    ///< UDP sequence or CAN alive counter jumps
  std::uint64_t lost = 0;             ///< values skipped by those jumps
  std::uint64_t out_of_order = 0;     ///< duplicates or steps back
  std::uint64_t foreign = 0;          ///< frames/datagrams that are not ours
  std::uint64_t incomplete = 0;       ///< CAN: a pose with frames missing
  [[nodiscard]] std::uint64_t problems() const {
    return crc_errors + malformed + sequence_gaps + out_of_order + incomplete;
  }
};

class ListenOutput {
 public:
  /// `tum_path` empty: no trajectory. Throws std::runtime_error if it cannot be written.
  ListenOutput(bool quiet, const std::filesystem::path& tum_path);
  ~ListenOutput();
  ListenOutput(const ListenOutput&) = delete;
  ListenOutput& operator=(const ListenOutput&) = delete;

  /// Prints a pose line (unless quiet) and appends it to the TUM file, unless its time is not
  /// after the last pose written (a duplicate, or the FD copy of a classic pose): a TUM file
  /// needs strictly increasing stamps.
  void pose(const char* source, std::uint64_t sequence, const PoseEstimate& pose);
  void line(const std::string& text);    ///< an informational line (unless quiet)
  void problem(const std::string& text); ///< always printed, to stderr, at most 100 times
  /// Closes the TUM file and prints the summary line. False (after saying why on stderr) if
  /// the TUM file could not be written completely.
  bool finish();

  Totals totals;

 private:
  bool quiet_;
  std::filesystem::path tum_path_;
  std::FILE* tum_ = nullptr;
  std::optional<std::int64_t> last_tum_stamp_ns_;
  std::uint64_t problems_printed_ = 0;
};

}  // namespace saloam::listen
