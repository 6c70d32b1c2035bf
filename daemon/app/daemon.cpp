#include "daemon/app/daemon.hpp"

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <cstring>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "core/parallel/background.hpp"
#include "core/parallel/helper_thread.hpp"
#include "daemon/app/builtin_calibration.hpp"
#include "daemon/app/clock.hpp"
#include "daemon/app/map_export.hpp"
#include "daemon/app/thread_cpu.hpp"
#include "drivers/source/ipv4.hpp"
#include "drivers/source/pcap_source.hpp"
#include "drivers/source/udp_source.hpp"

namespace saloam::app {
namespace {

// The scans' point buffers the pipeline keeps once it has run: one in each slot of its input
// and mapping queues (a push swaps buffers with the slot), odometry's and mapping's, and the
// one odometry hands over.
std::size_t pipeline_buffers(const pipeline::PipelineConfig& method) {
  return method.input_capacity + method.mapping_capacity + 3;
}

constexpr std::int64_t kMs = 1'000'000;

std::uint64_t rejected_packets(const velodyne::PacketCounters& c) {
  return c.wrong_size.load(std::memory_order_relaxed) + c.bad_bank_id.load(std::memory_order_relaxed) +
         c.bad_azimuth.load(std::memory_order_relaxed) + c.foreign_source.load(std::memory_order_relaxed) +
         c.not_udp.load(std::memory_order_relaxed);
}

std::uint64_t can_dropped(const can::CanCounters& c) {
  return c.dropped_queue_full + c.dropped_link_down + c.dropped_no_interface + c.dropped_other;
}

std::uint64_t udp_dropped(const udp_pose::UdpCounters& c) {
  return c.dropped_queue_full + c.dropped_unreachable + c.dropped_other;
}

// "p50 X ms p99 Y ms max Z ms" of a whole run's histogram, for the exit log.
std::string run_percentiles(const status::LatencySnapshot& s) {
  return fmt::format("p50 {:.2f} ms p99 {:.2f} ms max {:.2f} ms", s.quantile_us(0.5) * 1e-3, s.quantile_us(0.99) * 1e-3,
                     s.quantile_us(1.0) * 1e-3);
}

pipeline::PipelineConfig pipeline_config(const settings::DaemonConfig& daemon, const RunMode& mode) {
  pipeline::PipelineConfig config = daemon.method;
  config.mode = mode.lossless ? pipeline::PipelineMode::kLockstep : pipeline::PipelineMode::kRealTime;
  return config;
}

}  // namespace

RunMode run_mode(const settings::DaemonConfig& config) {
  RunMode mode;
  mode.replay = config.input.kind == settings::InputKind::kPcap;
  switch (config.pipeline.mode) {
    case settings::PipelineModeChoice::kAuto: mode.lossless = mode.replay && !config.input.pcap.rate.paced(); break;
    case settings::PipelineModeChoice::kLockstep: mode.lossless = true; break;
    case settings::PipelineModeChoice::kRealTime: mode.lossless = false; break;
  }
  return mode;
}

Daemon::Daemon(settings::DaemonConfig config)
    : config_(std::move(config)),
      mode_(run_mode(config_)),
      start_ns_(monotonic_ns()),
      packets_(config_.input.ring_packets, mode_.lossless ? ring::FullPolicy::kDropNewest : config_.input.ring_policy),
      scans_(config_.pipeline.scan_queue, ring::FullPolicy::kDropNewest),
      // Room for the buffers warm_up() makes, and then one back per scan pushed (the decoder
      // takes one per scan).
      spare_buffers_(
          std::bit_ceil(std::max<std::size_t>(config_.pipeline.scan_queue, pipeline_buffers(config_.method) + 1)),
          ring::FullPolicy::kDropNewest),
      receiver_events_(config_.logging.event_ring, "receiver"),
      decoder_events_(config_.logging.event_ring, "decoder"),
      labels_events_(config_.logging.event_ring, "labeller"),
      publisher_events_(config_.logging.event_ring, "publisher"),
      receiver_control_("receiver", stall_at(settings::StallStage::kReceiver)),
      decoder_control_("decoder", stall_at(settings::StallStage::kDecoder)),
      labels_control_("labels", stall_at(settings::StallStage::kLabels)),
      publisher_control_("publisher", stall_at(settings::StallStage::kPublisher)),
      monitor_(std::int64_t{config_.supervisor.stall_timeout_ms} * kMs),
      tracker_(std::int64_t{config_.status.period_ms} * kMs),
      presence_(std::int64_t{config_.status.sensor_timeout_ms} * kMs),
      drain_(std::int64_t{config_.logging.warning_interval_s} * 1'000'000'000),
      warnings_(std::int64_t{config_.logging.warning_interval_s} * 1'000'000'000) {
  const auto& c = config_;
  const std::string calibration_path = settings::resolve(c, c.sensor.calibration).string();
  calibration_ = load_sensor_calibration(c.sensor.model, calibration_path);
  if (calibration_path.empty()) {
    spdlog::warn("sensor.calibration is empty: using the nominal {} calibration built into saloamd; a real unit "
                 "needs its own file",
                 velodyne::to_string(c.sensor.model));
  }
  decoder_ = std::make_unique<velodyne::Decoder>(c.sensor.model, c.sensor.return_mode, calibration_, c.decoder);
  labeller_ = make_scan_labeller(c);
  // In real time the labeller labels a scan's parts as they arrive. Lossless, the scans come as
  // fast as it labels them: nothing to overlap, and the hand-overs would only add copies.
  arriving_ = std::make_unique<ArrivingPoints>(
      mode_.lossless ? std::vector<std::uint32_t>{} : labeller_->arrived_wanted_at_cdeg(), c.assembler.reserve_points);

  if (mode_.replay) {
    source::PcapSourceConfig pcap = c.input.pcap;
    pcap.path = settings::resolve(c, c.input.pcap.path.string());
    source_ = std::make_unique<source::PcapSource>(pcap, counters_);
  } else {
    source::UdpSourceConfig udp = c.input.udp;
    if (!c.input.sensor_address.empty()) udp.source_ipv4 = source::parse_ipv4(c.input.sensor_address);
    auto live = std::make_unique<source::UdpSource>(udp, counters_);
    udp_source_ = live.get();
    source_ = std::move(live);
  }
  if (c.udp_enabled) {
    std::string error;
    udp_ = std::make_unique<udp_pose::UdpPublisher>(c.udp);
    status_udp_ = std::make_unique<udp_pose::UdpPublisher>(c.udp);
    if (!udp_->open(error) || !status_udp_->open(error)) throw std::runtime_error(error);
  }
  if (c.can_enabled) can_ = std::make_unique<can::CanPublisher>(c.can);

  // In real time the other CPU is mostly idle when a stage splits its work: wake its helper
  // there, and let it poll through the gaps between a stage's forks. Lossless (a replay at
  // --rate max) every CPU is busy: the kernel's choice is better, and polling takes cycles.
  parallel::set_other_cpus_idle(!mode_.lossless);
  pipeline_ = std::make_unique<pipeline::Pipeline>(pipeline_config(c, mode_), nullptr,  // names its threads
                                                   [this] { publisher_bell_.ring(); });
  warm_up();

  ReceiverConfig receiver;
  receiver.read_timeout = std::chrono::milliseconds(c.input.read_timeout_ms);
  receiver.lossless = mode_.lossless;
  receiver.restamp = mode_.replay && !mode_.lossless;
  receiver_ = std::make_unique<Receiver>(*source_, udp_source_, packets_, counters_, decoder_bell_, receiver_events_,
                                         receiver_control_, receiver);
  DecoderStageConfig decoding;
  decoding.assembler = c.assembler;
  decoding.lossless = mode_.lossless;
  decoding.poll_stalls = !mode_.lossless;
  decoder_stage_ = std::make_unique<DecoderStage>(packets_, decoder_bell_, receiver_control_, *decoder_, counters_, scans_,
                                                  spare_buffers_, *arriving_, labels_bell_, decoder_events_,
                                                  decoder_control_, decoding);
  label_stage_ = std::make_unique<LabelStage>(scans_, spare_buffers_, *arriving_, labels_bell_, decoder_control_,
                                              *labeller_, *pipeline_, labels_events_, labels_control_);
  // Latency needs host receive stamps: live packets, or a paced (restamped) replay.
  publisher_stage_ = std::make_unique<PublisherStage>(*pipeline_, publisher_bell_, labels_control_, *label_stage_,
                                                      can_.get(), udp_.get(),
                                                      publisher_events_, publisher_control_, !mode_.lossless,
                                                      HeldPoseConfig{std::int64_t{c.status.held_pose_period_ms} * kMs});
  for (auto* queue : {&receiver_events_, &decoder_events_, &labels_events_, &publisher_events_}) drain_.add(*queue);
}

Daemon::~Daemon() {
  if (!stopped_) shutdown("destroyed");
}

std::int64_t Daemon::stall_at(settings::StallStage stage) const {
  if (config_.debug.stall_stage != stage || stage == settings::StallStage::kNone) return -1;
  return start_ns_ + static_cast<std::int64_t>(config_.debug.stall_after_s * 1e9);
}

int Daemon::run() {
  spdlog::info("saloamd: {} -> decoder ({} {}, calibration {}, {} lasers) -> labels {} -> {} pipeline -> {}{}{}",
               source_->describe(), velodyne::to_string(config_.sensor.model),
               velodyne::to_string(config_.sensor.return_mode), calibration_.source, calibration_.laser_count(),
               udp_pose::to_string(labeller_->source()), mode_.lossless ? "lockstep" : "real-time",
               can_ ? fmt::format("CAN {} ", config_.can.interface) : "",
               udp_ ? fmt::format("UDP {}:{}", config_.udp.destination, config_.udp.pose_port) : "",
               udp_ && config_.udp.status_port ? fmt::format(" (status :{})", config_.udp.status_port) : "");
  if (can_) {
    // The first open here, before the threads: its outcome belongs in the start-up's lines. The
    // publisher thread owns the publisher from its start and reports the later failures.
    can_->poll(monotonic_ns());
    if (can_->counters().open) {
      spdlog::info("CAN {}: open", config_.can.interface);
    } else {
      spdlog::warn("{}; saloamd runs on without CAN and tries again every {} ms", can_->last_open_error(),
                   config_.can.reopen_interval_ns / kMs);
    }
  }
  // Told now rather than when the map is asked for (SIGUSR1, shutdown), hours later.
  const std::filesystem::path map_folder = std::filesystem::absolute(map_path()).parent_path();
  std::error_code error;
  if (!std::filesystem::is_directory(map_folder, error)) {
    spdlog::warn("map.path: the folder {} does not exist: the map cannot be saved (SIGUSR1{})", map_folder.string(),
                 config_.map.save_on_shutdown ? ", shutdown" : "");
  }
  if (notifier_.watchdog_interval_ns() > 0) {
    spdlog::info("systemd watchdog: {} ms, pinged every {} ms while every stage progresses",
                 notifier_.watchdog_interval_ns() / kMs, notifier_.watchdog_interval_ns() / 2 / kMs);
  }
  publisher_stage_->start();
  label_stage_->start();
  decoder_stage_->start();
  receiver_->start();
  supervise();
  return exit_status_;
}

// The labeller and odometry grow their per-point buffers on a full synthetic scan before the
// first real one: the first poses after start were 60-75 ms late (twice the usual), their
// buffers growing and being touched for the first time.
void Daemon::warm_up() {
  const auto start = std::chrono::steady_clock::now();
  pipeline::ScanInput input;
  input.scan = warm_up_scan(calibration_);
  labeller_->warm_up(input.scan, input.labels, input.label_kind);
  const double labels_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const std::size_t points_made = input.scan.points.size();
  const bool labelled = input.label_kind != preprocess::LabelKind::kNone;
  pipeline_->warm_up(input);  // odometry's part runs on its thread, before the first scan (`input` is swapped)
  // Point buffers for as many scans as the pipeline keeps: the decoder's first scans fill these
  // instead of fresh ones, each ~5 MB to map and to fault in (memory locked: to populate) on
  // the decoder's thread while the labeller works beside it.
  for (std::size_t k = 0; k < pipeline_buffers(config_.method); ++k) {
    std::vector<LidarPoint> points(std::max<std::size_t>(config_.assembler.reserve_points, points_made));
    points.clear();  // the capacity, touched
    spare_buffers_.try_push(std::move(points));
  }
  spdlog::info("warm-up: a full revolution of {} points, {} in {:.0f} ms, handed to odometry", points_made,
               labelled ? "made and labelled" : "made (no labeller to warm up)", labels_ms);
}

void Daemon::supervise() {
  const auto period = std::chrono::milliseconds(config_.supervisor.tick_ms);
  std::string reason;
  bool drain = false;
  for (;;) {
    const char* name = nullptr;
    const auto signal = signals_.wait(period, &name);
    if (signal == DaemonSignal::kStop) {
      reason = fmt::format("SIG{}", name ? name : "?");
      break;
    }
    if (signal == DaemonSignal::kSaveMap) {
      if (config_.method.mapping_enabled) {
        // The mapping thread copies its map between two scans; written below once ready.
        pipeline_->request_map_snapshot();
        map_save_pending_ = true;
      } else {
        spdlog::warn("SIGUSR1: no map to save (mapping.enabled is false)");
      }
    }
    if (map_save_pending_) {
      if (auto points = pipeline_->take_map_snapshot()) {
        map_save_pending_ = false;
        save_map("SIGUSR1", &*points);
      }
    }
    tick(monotonic_ns());
    if (const auto error = receiver_->error()) {
      spdlog::error("{}: {}", source_->describe(), *error);
      reason = "the packet source failed";
      exit_status_ = 1;
      break;
    }
    if (publisher_control_.finished()) {
      reason = "the end of the capture";
      drain = true;
      break;
    }
  }
  shutdown(reason, drain);
}

void Daemon::tick(std::int64_t now_ns) {
  drain_.drain(realtime_ns());
  bool changed = false;
  // A lossless replay waits for the pipeline, so a pause in packets says nothing about the
  // "sensor": it is present while the receiver runs, and stays so once the capture has ended
  // (the scans still queued are published as they are, not flagged sensor-lost between held poses).
  // A capture read to its end before the first look still counts its packets once: else it
  // would never have been present, and every status would say sensor lost.
  const bool replay_over = mode_.lossless && receiver_control_.finished() && presence_.ever_seen();
  const std::uint64_t seen = mode_.lossless
                                 ? counters_.received.load(std::memory_order_relaxed) + receiver_control_.heartbeat()
                                 : counters_.received.load(std::memory_order_relaxed);
  switch (replay_over ? status::PresenceChange::kNone : presence_.observe(now_ns, seen)) {
    case status::PresenceChange::kLost:
      spdlog::warn("sensor lost: no packet for {} ms ({})", config_.status.sensor_timeout_ms, source_->describe());
      changed = true;
      break;
    case status::PresenceChange::kBack:
      spdlog::info("sensor {}: packets arriving ({})", presence_.losses() ? "back" : "present", source_->describe());
      changed = true;
      break;
    case status::PresenceChange::kNone: break;
  }
  publisher_stage_->set_sensor_lost(presence_.ever_seen() && !presence_.present());
  // While stopping, the loops end one by one: that is neither a stall nor a recovery.
  if (!stopped_) check_progress(now_ns);
  if (!notifier_.is_ready() && decoder_stage_->first_scan_decoded()) {
    notifier_.ready("first scan decoded");
    spdlog::info("ready: sockets bound and the first scan decoded ({} s after start)",
                 fmt::format("{:.2f}", static_cast<double>(now_ns - start_ns_) * 1e-9));
  }
  warn_on_counters();
  const status::StatusSample s = sample(now_ns);
  changed = changed || (reports_ > 0 && tracker_.changed(s));
  if (now_ns >= next_status_ns_ || changed) report_status(now_ns, now_ns >= next_status_ns_, changed);
}

void Daemon::check_progress(std::int64_t now_ns) {
  const auto& stalls = monitor_.check(now_ns, probes());
  std::string stalled;
  for (const auto& stall : stalls) stalled += (stalled.empty() ? "" : ", ") + stall.stage;
  if (stalled != stalled_) {
    if (stalled.empty()) {
      spdlog::info("every stage makes progress again: watchdog pings resume");
    } else {
      for (const auto& stall : stalls) spdlog::error("stage {} stalled: {}; watchdog pings stop", stall.stage, stall.reason);
    }
    stalled_ = stalled;
  }
  notifier_.watchdog(now_ns, monitor_.healthy());
}

void Daemon::report_status(std::int64_t now_ns, bool periodic, bool changed) {
  const udp_pose::StatusReport report = tracker_.report(sample(now_ns), periodic);
  if (status_udp_) status_udp_->publish_status(report);
  notifier_.status(status::short_status(report));
  const std::uint32_t every = config_.status.log_every_reports;
  if (changed || (every != 0 && reports_ % every == 0)) spdlog::info("status: {}", status::describe(report));
  ++reports_;
  if (periodic) {
    next_status_ns_ = now_ns + std::int64_t{config_.status.period_ms} * kMs;
    thread_cpu_ = merge_thread_cpu(thread_cpu_, thread_cpu_times());
  }
}

void Daemon::warn_on_counters() {
  const std::int64_t now = realtime_ns();
  const parallel::BackgroundCounts background = parallel::background_counts();
  if (background.refused != background_refused_seen_) {
    spdlog::warn("SCHED_BATCH refused to {} background threads ({}): they compete with the labeller and odometry "
                 "for the cores (allow sched_setscheduler, or set process.batch_background_threads false)",
                 background.refused, std::strerror(background.last_errno));
    background_refused_seen_ = background.refused;
  }
  if (can_) {
    const can::CanCounters c = can_->counters();
    const std::uint64_t dropped = can_dropped(c);
    if (dropped != can_dropped_seen_) {
      if (const auto held = warnings_.admit("can", now)) {
        spdlog::warn("CAN {}: {} frames dropped so far (queue full {}, link down {}, no interface {}, other {}; last "
                     "error: {}){}",
                     config_.can.interface, dropped, c.dropped_queue_full, c.dropped_link_down, c.dropped_no_interface,
                     c.dropped_other, c.last_errno ? std::strerror(c.last_errno) : "none",
                     logging::suppressed_suffix(*held));
      }
      can_dropped_seen_ = dropped;
    }
  }
  if (udp_) {
    const udp_pose::UdpCounters c = udp_->counters();
    const std::uint64_t dropped = udp_dropped(c) + udp_dropped(status_udp_->counters());
    if (dropped != udp_dropped_seen_) {
      if (const auto held = warnings_.admit("udp", now)) {
        spdlog::warn("UDP to {}: {} datagrams dropped so far (last error: {}){}", config_.udp.destination, dropped,
                     c.last_errno ? std::strerror(c.last_errno) : "none", logging::suppressed_suffix(*held));
      }
      udp_dropped_seen_ = dropped;
    }
  }
  const std::uint64_t rejected = rejected_packets(counters_);
  if (rejected != receiver_rejected_seen_) {
    if (const auto held = warnings_.admit("packets", now)) {
      const std::uint64_t wrong_size = counters_.wrong_size.load();
      const std::uint64_t bad_bank_id = counters_.bad_bank_id.load();
      const std::uint64_t bad_azimuth = counters_.bad_azimuth.load();
      const std::string model_hint = velodyne::wrong_model_hint(counters_, config_.sensor.model, "sensor.model");
      const std::string hint = model_hint.empty() ? "" : "; " + model_hint;
      spdlog::warn("{} packets rejected so far: wrong size {}, bad bank id {}, bad azimuth {}, foreign source {}, not "
                   "UDP {}{}{}",
                   rejected, wrong_size, bad_bank_id, bad_azimuth, counters_.foreign_source.load(),
                   counters_.not_udp.load(), hint, logging::suppressed_suffix(*held));
    }
    receiver_rejected_seen_ = rejected;
  }
}

status::StatusSample Daemon::sample(std::int64_t now_ns) const {
  using udp_pose::Stage;
  status::StatusSample s;
  s.host_stamp_ns = realtime_ns();
  s.monotonic_ns = now_ns;
  s.packets_total = counters_.received.load(std::memory_order_relaxed);
  s.scans_total = decoder_stage_->scans_emitted();
  s.poses_total = publisher_stage_->poses_published();
  const auto stats = pipeline_->stats();
  auto drop = [&](Stage stage) -> std::uint64_t& { return s.drops[static_cast<std::size_t>(stage)]; };
  drop(Stage::kReceiver) = rejected_packets(counters_) + receiver_->kernel_drops();
  drop(Stage::kRing) = counters_.ring_full.load(std::memory_order_relaxed);
  drop(Stage::kLabels) = decoder_stage_->scans_dropped() + label_stage_->label_failures();
  drop(Stage::kOdometry) = stats.input_dropped;
  drop(Stage::kMapping) = stats.mapping_dropped;
  drop(Stage::kPublisher) = stats.results_dropped;
  s.pose_status = publisher_stage_->last_pose_status();
  s.degenerate_axes = publisher_stage_->last_degenerate_axes();
  s.label_source = label_stage_->last_label_source();
  s.sensor_present = presence_.present();
  if (!s.sensor_present) s.pose_status |= kPoseSensorLost;
  if (can_) {
    const can::CanCounters c = can_->counters();
    s.can_open = c.open;
    s.can_frames_sent = c.frames_sent;
    s.can_frames_dropped = can_dropped(c);
    drop(Stage::kPublisher) += s.can_frames_dropped;
  }
  if (udp_) {
    const udp_pose::UdpCounters pose = udp_->counters();
    const udp_pose::UdpCounters status = status_udp_->counters();
    s.udp_datagrams_sent = pose.poses_sent + pose.json_sent + status.status_sent + status.json_sent;
    s.udp_datagrams_dropped = udp_dropped(pose) + udp_dropped(status);
    drop(Stage::kPublisher) += s.udp_datagrams_dropped;
  }
  publisher_stage_->latency().both.snapshot(s.latency);
  return s;
}

std::vector<supervisor::StageProbe> Daemon::probes() const {
  const auto ring = packets_.counters();
  const auto scans = scans_.counters();
  const auto stats = pipeline_->stats();
  return {
      // A loop that has finished (the end of a replay) no longer beats, and is not stalled.
      {"receiver", !receiver_control_.finished(), receiver_control_.heartbeat(), 0, 0},
      {"decoder", !decoder_control_.finished(), decoder_control_.heartbeat(), ring.pushed,
       ring.popped + ring.dropped_oldest},
      {"labels", !labels_control_.finished(), labels_control_.heartbeat(), scans.pushed,
       scans.popped + scans.dropped_oldest},
      {"odometry", false, 0, stats.pushed, stats.odometry_done},
      {"publisher", !publisher_control_.finished(), publisher_control_.heartbeat(), stats.odometry_done,
       publisher_stage_->poses_published() + stats.results_dropped},
  };
}

std::filesystem::path Daemon::map_path() const {
  const char* state = std::getenv("STATE_DIRECTORY");  // systemd's StateDirectory=
  std::filesystem::path path = config_.map.path;
  if (path.is_relative() && state != nullptr) path = std::filesystem::path(state) / path;
  return path;
}

void Daemon::save_map(const char* why, const std::vector<map::ExportedPoint>* snapshot) {
  const std::filesystem::path path = map_path();
  try {
    const MapExportSummary summary = snapshot != nullptr ? export_map(*snapshot, path, config_.map.format)
                                                         : export_map(*pipeline_, path, config_.map.format);
    spdlog::info("{}: map saved to {} ({} points, {:.0f} ms)", why, path.string(), summary.points, summary.elapsed_ms);
  } catch (const std::exception& e) {
    spdlog::error("{}: map not saved: {}", why, e.what());
  }
}

void Daemon::log_run_latency() const {
  const PublisherLatency& latency = publisher_stage_->latency();
  std::string text;
  for (const auto& [name, histogram] : {std::pair<const char*, const status::LatencyHistogram*>{"UDP", &latency.udp},
                                        {"CAN", &latency.can}, {"both", &latency.both}}) {
    status::LatencySnapshot s;
    histogram->snapshot(s);
    if (s.total() == 0) continue;
    text += fmt::format("{}{} {}", text.empty() ? "" : ", ", name, run_percentiles(s));
  }
  if (!text.empty()) spdlog::info("latency over the run (last packet of a scan -> sent): {}", text);
  status::LatencySnapshot labels;
  label_stage_->label_time().snapshot(labels);
  if (labels.total() != 0) {
    spdlog::info("labels thread per scan (wall time, labels {}): {}", udp_pose::to_string(labeller_->source()),
                 run_percentiles(labels));
  }
  status::LatencySnapshot arrived;
  label_stage_->arrived_label_time().snapshot(arrived);
  if (arrived.total() != 0) {
    spdlog::info("labels thread while a scan arrives, per hand-over (wall time, {} handed over, {} lost): {}",
                 arriving_->pieces_handed(), arriving_->pieces_lost(), run_percentiles(arrived));
  }
  status::LatencySnapshot odometry;
  latency.odometry.snapshot(odometry);
  if (odometry.total() != 0) {
    const auto stats = pipeline_->stats();
    spdlog::info("odometry thread per scan (wall time, core/pipeline's timings): {}; "
                 "pipeline CPU: odometry {:.2f} s, mapping {:.2f} s for {} scans",
                 run_percentiles(odometry), stats.odometry_cpu_s, stats.mapping_cpu_s, stats.odometry_done);
  }
}

void Daemon::shutdown(const std::string& reason, bool drain) {
  if (stopped_) return;
  stopped_ = true;
  const std::int64_t begin_ns = monotonic_ns();
  notifier_.stopping("stopping: " + reason);
  spdlog::info("stopping: {}", reason);
  const double run_s = static_cast<double>(begin_ns - start_ns_) * 1e-9;
  const auto cpu = merge_thread_cpu(thread_cpu_, thread_cpu_times());
  // Upstream first, each loop ends within its bounded wait; the publisher before the pipeline's
  // join, which consumes the remaining results itself.
  receiver_->stop();
  decoder_stage_->stop();
  label_stage_->stop();
  publisher_stage_->stop();
  // On a signal the scans still queued are skipped rather than worked through: on a loaded
  // machine a drain could take longer than the second a stop may.
  if (!drain) pipeline_->stop();
  pipeline_->join();
  const pipeline::PipelineStats stopped = pipeline_->stats();
  if (stopped.stop_discarded + stopped.stop_discarded_mapping > 0) {
    spdlog::info("stop: {} queued scans skipped by odometry, {} by mapping", stopped.stop_discarded,
                 stopped.stop_discarded_mapping);
  }
  tick(monotonic_ns());
  report_status(monotonic_ns(), false, true);
  if (config_.map.save_on_shutdown) save_map("shutdown");
  spdlog::info("thread CPU over {:.1f} s: {}", run_s, describe_thread_cpu(cpu, run_s));
  if (parallel::background_scheduling()) {
    const parallel::BackgroundCounts background = parallel::background_counts();
    spdlog::info("background threads (receiver, decoder, mapping): {} ran as SCHED_BATCH, {} refused", background.batch,
                 background.refused);
  }
  log_run_latency();
  spdlog::info("stopped in {:.0f} ms: {} packets, {} scans, {} poses published (and {} held while the sensor was "
               "lost); {} scan buffers came back from the pipeline for reuse",
               (monotonic_ns() - begin_ns) * 1e-6, counters_.received.load(), decoder_stage_->scans_emitted(),
               publisher_stage_->poses_published(), publisher_stage_->held_poses_published(),
               decoder_stage_->buffers_reused());
  drain_.drain(realtime_ns());
}

}  // namespace saloam::app
