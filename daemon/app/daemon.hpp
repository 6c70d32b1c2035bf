#pragma once
// saloamd as one object: builds every stage from the config, runs the threads, and supervises
// them from the calling thread until a stop signal or the end of a replay.
//
//   receiver ──packet ring──> decoder ──scan queue──> labeller ──> pipeline ──> publisher
//   (recv)                    (decode)                (labels)     (odometry,   (publish: CAN, UDP)
//                                                                    mapping)
//   supervisor (the calling thread): signals, status at 1 Hz and on change, progress checks,
//   sd_notify READY/WATCHDOG/STATUS/STOPPING, the hot threads' events into the log.
//
// Hot threads never log, never block on I/O and never wait for a slower stage in real time.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "daemon/app/decoder_stage.hpp"
#include "daemon/app/doorbell.hpp"
#include "daemon/app/label_stage.hpp"
#include "core/pipeline/pipeline.hpp"
#include "daemon/app/publisher_stage.hpp"
#include "daemon/app/receiver.hpp"
#include "daemon/app/scan_labeller.hpp"
#include "daemon/app/signals.hpp"
#include "daemon/app/thread_cpu.hpp"
#include "daemon/logging/event_drain.hpp"
#include "daemon/logging/event_queue.hpp"
#include "daemon/logging/rate_limiter.hpp"
#include "daemon/settings/daemon_config.hpp"
#include "daemon/status/sensor_presence.hpp"
#include "daemon/status/status_tracker.hpp"
#include "daemon/supervisor/progress_monitor.hpp"
#include "daemon/supervisor/systemd_notifier.hpp"
#include "drivers/can/can_publisher.hpp"
#include "drivers/source/packet_source.hpp"
#include "drivers/udp_pose/udp_publisher.hpp"
#include "drivers/velodyne/calibration.hpp"
#include "drivers/velodyne/decoder.hpp"

namespace saloam::app {

/// How a replay or live run is driven (derived from the config).
struct RunMode {
  bool replay = false;    ///< input is a pcap
  bool lossless = false;  ///< nothing is dropped: stages wait (lockstep)
};
RunMode run_mode(const settings::DaemonConfig& config);

class Daemon {
 public:
  /// Loads the calibration, opens the source and the publishers' sockets. Throws with a
  /// message naming the key, file or socket when something cannot be set up.
  explicit Daemon(settings::DaemonConfig config);
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  /// Runs until SIGTERM/SIGINT/SIGHUP or the end of a replay; returns the exit status
  /// (0, or 1 when the source failed). Call from the thread that blocked the signals.
  int run();

 private:
  void supervise();
  void warm_up();
  void tick(std::int64_t now_ns);
  /// `periodic`: the regular report (else one on change); `changed`: always logged.
  void report_status(std::int64_t now_ns, bool periodic, bool changed);
  void warn_on_counters();
  /// Stops every stage. `drain`: the pipeline works through what it holds (the end of a
  /// capture: mapping's last scans reach the map); else it skips it (a signal: within a second).
  void shutdown(const std::string& reason, bool drain = false);
  /// map.path, under $STATE_DIRECTORY when relative and systemd gives one.
  std::filesystem::path map_path() const;
  /// Writes the snapshot given, or else the joined pipeline's map.
  void save_map(const char* why, const std::vector<map::ExportedPoint>* snapshot = nullptr);
  /// Stalls (logged on change) and the watchdog ping.
  void check_progress(std::int64_t now_ns);
  void log_run_latency() const;
  status::StatusSample sample(std::int64_t now_ns) const;
  std::vector<supervisor::StageProbe> probes() const;
  std::int64_t stall_at(settings::StallStage stage) const;

  settings::DaemonConfig config_;
  RunMode mode_;
  std::int64_t start_ns_ = 0;  // monotonic
  velodyne::PacketCounters counters_;
  velodyne::Calibration calibration_;
  std::unique_ptr<velodyne::Decoder> decoder_;
  std::unique_ptr<source::PacketSource> source_;
  const source::UdpSource* udp_source_ = nullptr;
  PacketRing packets_;
  ScanQueue scans_;
  SpareBuffers spare_buffers_;
  Doorbell decoder_bell_;
  Doorbell labels_bell_;
  Doorbell publisher_bell_;  // rung by the pipeline's threads: declared before pipeline_, destroyed after
  logging::EventQueue receiver_events_, decoder_events_, labels_events_, publisher_events_;
  StageControl receiver_control_, decoder_control_, labels_control_, publisher_control_;
  std::unique_ptr<ScanLabeller> labeller_;
  std::unique_ptr<ArrivingPoints> arriving_;  // decoder -> labeller, while a scan arrives
  std::unique_ptr<pipeline::Pipeline> pipeline_;
  std::unique_ptr<can::CanPublisher> can_;
  std::unique_ptr<udp_pose::UdpPublisher> udp_;
  std::unique_ptr<udp_pose::UdpPublisher> status_udp_;  // the supervisor's own socket
  std::unique_ptr<Receiver> receiver_;
  std::unique_ptr<DecoderStage> decoder_stage_;
  std::unique_ptr<LabelStage> label_stage_;
  std::unique_ptr<PublisherStage> publisher_stage_;

  SignalFd signals_;
  supervisor::SystemdNotifier notifier_;
  supervisor::ProgressMonitor monitor_;
  status::StatusTracker tracker_;
  status::SensorPresence presence_;
  logging::EventDrain drain_;
  logging::RateLimiter warnings_;
  std::int64_t next_status_ns_ = 0;
  std::uint64_t reports_ = 0;
  std::string stalled_;  // names of the stalled stages at the last tick ("" = healthy)
  std::uint64_t can_dropped_seen_ = 0;
  std::uint32_t background_refused_seen_ = 0;
  std::uint64_t udp_dropped_seen_ = 0;
  std::uint64_t receiver_rejected_seen_ = 0;
  std::vector<ThreadCpu> thread_cpu_;  // at the last periodic report (threads may be gone at exit)
  int exit_status_ = 0;
  bool stopped_ = false;
  bool map_save_pending_ = false;  // SIGUSR1 asked for a snapshot that is not written yet
};

}  // namespace saloam::app
