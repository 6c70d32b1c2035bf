#include "daemon/settings/daemon_config.hpp"

#include <fmt/format.h>

#include <limits>
#include <stdexcept>

#include "daemon/settings/method_config.hpp"
#include "daemon/settings/yaml_visitors.hpp"
#include "drivers/source/ipv4.hpp"

namespace saloam::settings {
namespace {

constexpr std::uint32_t kU32Max = std::numeric_limits<std::uint32_t>::max();
constexpr int kIntMax = std::numeric_limits<int>::max();

constexpr EnumName<velodyne::Model> kModels[] = {
    {"hdl64e-s2", velodyne::Model::kHdl64eS2}, {"hdl64e-s2.1", velodyne::Model::kHdl64eS21},
    {"hdl64e-s3", velodyne::Model::kHdl64eS3}, {"hdl32e", velodyne::Model::kHdl32e},
    {"vlp16", velodyne::Model::kVlp16}};
constexpr EnumName<velodyne::ReturnMode> kReturnModes[] = {{"strongest", velodyne::ReturnMode::kStrongest},
                                                           {"last", velodyne::ReturnMode::kLast},
                                                           {"dual", velodyne::ReturnMode::kDual}};
constexpr EnumName<InputKind> kInputKinds[] = {{"udp", InputKind::kUdp}, {"pcap", InputKind::kPcap}};
constexpr EnumName<ring::FullPolicy> kPolicies[] = {{"drop-oldest", ring::FullPolicy::kDropOldest},
                                                    {"drop-newest", ring::FullPolicy::kDropNewest}};
constexpr EnumName<velodyne::IntensityConvention> kIntensity[] = {
    {"velodyne-manual", velodyne::IntensityConvention::kVelodyneManual},
    {"ros-driver", velodyne::IntensityConvention::kRosDriver}};
constexpr EnumName<LabelKind> kLabelKinds[] = {
    {"rules", LabelKind::kRules}, {"sidecar", LabelKind::kSidecar}, {"none", LabelKind::kNone}};
constexpr EnumName<PipelineModeChoice> kPipelineModes[] = {{"auto", PipelineModeChoice::kAuto},
                                                           {"real-time", PipelineModeChoice::kRealTime},
                                                           {"lockstep", PipelineModeChoice::kLockstep}};
constexpr EnumName<can::CanFormat> kCanFormats[] = {
    {"classic", can::CanFormat::kClassic}, {"fd", can::CanFormat::kFd}, {"both", can::CanFormat::kBoth}};
constexpr EnumName<MapFormatChoice> kMapFormats[] = {{"pcd", MapFormatChoice::kPcd}, {"ply", MapFormatChoice::kPly}};
constexpr EnumName<StallStage> kStallStages[] = {{"none", StallStage::kNone},
                                                 {"receiver", StallStage::kReceiver},
                                                 {"decoder", StallStage::kDecoder},
                                                 {"labels", StallStage::kLabels},
                                                 {"publisher", StallStage::kPublisher}};

bool is_power_of_two(std::uint64_t n) { return n != 0 && (n & (n - 1)) == 0; }

void bind_sensor(ConfigVisitor& v, SensorConfig& c) {
  enum_choice(v, "model", c.model, kModels, "Sensor model (all use the 1206-byte data packet)");
  enum_choice(v, "return_mode", c.return_mode, kReturnModes,
              "Return mode the sensor is set to (dual: HDL-64E S3, HDL-32E, VLP-16)");
  v.value("calibration", c.calibration,
          "Calibration of this unit, ROS YAML or Velodyne db.xml, relative to this file; \"\" = the nominal "
          "calibration of the model built into saloamd (logged as a warning)");
}

void bind_input(ConfigVisitor& v, InputConfig& c) {
  enum_choice(v, "source", c.kind, kInputKinds, "Where packets come from: the live sensor (udp) or a capture (pcap)");
  v.section("udp", "Live packets from the sensor (input.source: udp).", [&](ConfigVisitor& u) {
    auto& s = c.udp;
    u.value("bind_address", s.bind_address, "Local IPv4 address to bind (0.0.0.0: all; a multicast group to receive it)");
    u.value("port", s.port, std::uint16_t{1}, std::uint16_t{65535}, "UDP port the sensor sends data packets to");
    u.value("sensor_address", c.sensor_address,
            "Accept packets only from this IPv4 address; \"\" = any sender (others are counted as foreign)");
    u.value("sensor_port", s.source_port, std::uint16_t{0}, std::uint16_t{65535},
            "Accept packets only from this source port; 0 = any");
    u.value("multicast_group", s.multicast_group, "IPv4 multicast group to join; \"\" = unicast/broadcast");
    u.value("multicast_interface", s.multicast_interface, "Address of the local interface to join the group on");
    u.value("receive_buffer_bytes", s.receive_buffer_bytes, 65536, kIntMax,
            "SO_RCVBUF request, bytes (8 MiB is about 2 s of HDL-64E S2 traffic; capped by net.core.rmem_max)");
    std::uint64_t batch = s.batch_size;
    u.value("batch_size", batch, std::uint64_t{1}, std::uint64_t{1024}, "Datagrams per recvmmsg call");
    s.batch_size = batch;
  });
  v.section("pcap", "Replay of a capture (input.source: pcap, or the --pcap option).", [&](ConfigVisitor& p) {
    auto& s = c.pcap;
    std::string path = s.path.string();
    p.value("path", path, "Capture to replay (.pcap or .pcapng), relative to this file");
    s.path = path;
    std::string rate = s.rate.to_string();
    p.value("rate", rate, "Replay speed: capture (as recorded), max (as fast as the pipeline goes) or a factor such as 2");
    if (v.loading()) {
      const auto parsed = source::ReplayRate::parse(rate);
      if (!parsed) p.fail("rate", fmt::format("'{}' is not capture, max or a positive factor", rate));
      s.rate = *parsed;
    }
    p.value("loop", s.loop, "Start again at the end of the capture");
    p.value("port", s.destination_port, std::uint16_t{0}, std::uint16_t{65535},
            "UDP destination port of the data packets in the capture; 0 = any");
  });
  v.value("ring_packets", c.ring_packets, 16U, 1U << 20,
          "Packets queued between receiver and decoder, a power of two (8192: 2.4 s of HDL-64E S2)");
  if (v.loading() && !is_power_of_two(c.ring_packets)) v.fail("ring_packets", "must be a power of two");
  enum_choice(v, "ring_policy", c.ring_policy, kPolicies,
              "Live input: which packet a full ring drops (drop-oldest keeps the freshest data)");
  v.value("read_timeout_ms", c.read_timeout_ms, 1U, 1000U,
          "Longest wait of the receiver for a packet, ms (bounds shutdown and heartbeat)");
}

void bind_decoder(ConfigVisitor& v, velodyne::DecoderConfig& c) {
  range_gate(v, c.min_range_m, 0.0F, 10.0F, "Returns nearer than this are dropped (sensor cover, roof), m",
             c.max_range_m, 1.0F, 131.0F, "Returns farther than this are dropped, m");
  enum_choice(v, "intensity", c.intensity, kIntensity,
              "Focal-distance unit of the intensity correction: the manual's (cm) or the ROS driver's (m)");
  v.value("follow_packet_return_mode", c.follow_packet_return_mode,
          "HDL-32E/VLP-16: take the return mode from packet byte 1204");
  v.value("follow_status_return_mode", c.follow_status_return_mode,
          "HDL-64E: follow the return mode stated by the status stream");
}

void bind_assembler(ConfigVisitor& v, velodyne::ScanAssemblerConfig& c) {
  v.value("cut_azimuth_cdeg", c.cut_azimuth_cdeg, std::uint16_t{0}, std::uint16_t{35999},
          "Azimuth where scans start, 0.01 deg (18000: behind the vehicle)");
  v.value("stall_timeout_ms", c.stall_timeout_ms, 10U, 10000U, "Close the open scan after this long without packets, ms");
  v.value("max_time_gap_ms", c.max_time_gap_ms, 1U, 10000U,
          "Device time may advance at most this much between packets, ms; more is a time jump");
  v.value("max_scan_duration_ms", c.max_scan_duration_ms, 50U, 10000U,
          "A scan longer than this (device time) is closed as a stall, ms");
  v.value("emit_partial_scans", c.emit_partial_scans,
          "Pass on scans that did not start at the cut (the first, after a stall); odometry expects whole turns");
  v.value("reserve_points", c.reserve_points, 1000U, 10'000'000U, "Points reserved per scan (one allocation per scan)");
}

void bind_can(ConfigVisitor& v, DaemonConfig& config) {
  auto& c = config.can;
  v.value("enabled", config.can_enabled, "Publish poses on CAN");
  v.value("interface", c.interface, "SocketCAN interface (a missing one is retried every reopen_interval_ms)");
  enum_choice(v, "format", c.format, kCanFormats,
              "classic: 7 frames of 8 bytes per pose; fd: one 64-byte frame (MTU 72); both (on an FD bus)");
  v.value("every_nth_pose", c.every_nth_pose, 1U, 1000U, "Publish every Nth pose (1: every scan, 10 Hz)");
  v.value("classic_base_id", c.ids.classic_base_id, std::uint16_t{0}, std::uint16_t{0x7F9},
          "CAN id of the first classic frame (768 = 0x300); the others follow; must match the DBC");
  v.value("fd_id", c.ids.fd_id, std::uint16_t{0}, std::uint16_t{0x7FF}, "CAN id of the FD frame (784 = 0x310)");
  v.value("data_id_base", c.ids.data_id_base, std::uint16_t{0}, std::uint16_t{0xFFF9},
          "E2E Profile 1 Data ID of classic frame i = base + i (4864 = 0x1300)");
  v.value("fd_data_id", c.ids.fd_data_id, std::uint16_t{0}, std::uint16_t{0xFFFF},
          "E2E Profile 5 Data ID of the FD frame (4880 = 0x1310)");
  v.value("fd_bit_rate_switch", c.ids.fd_bit_rate_switch, "Send the FD frame with bit-rate switch (CANFD_BRS)");
  v.value("send_buffer_bytes", c.send_buffer_bytes, 0, kIntMax, "SO_SNDBUF, bytes; 0 = kernel default");
  std::uint32_t reopen_ms = static_cast<std::uint32_t>(c.reopen_interval_ns / 1'000'000);
  v.value("reopen_interval_ms", reopen_ms, 10U, 600'000U, "Retry period for a missing interface, ms");
  c.reopen_interval_ns = std::int64_t{reopen_ms} * 1'000'000;
}

void bind_udp(ConfigVisitor& v, DaemonConfig& config) {
  auto& c = config.udp;
  v.value("enabled", config.udp_enabled, "Publish pose and status datagrams over UDP");
  v.value("destination", c.destination, "IPv4 destination, unicast or multicast (224.0.0.0/4)");
  v.value("pose_port", c.pose_port, std::uint16_t{1}, std::uint16_t{65535}, "Binary pose datagrams (docs/pose-datagram.md)");
  v.value("status_port", c.status_port, std::uint16_t{0}, std::uint16_t{65535}, "Binary status datagrams; 0 = off");
  v.value("json_port", c.json_port, std::uint16_t{0}, std::uint16_t{65535}, "JSON lines of poses and status (debugging); 0 = off");
  v.value("multicast_interface", c.multicast_interface, "IPv4 address of the outgoing interface; \"\" = routing table");
  v.value("multicast_ttl", c.multicast_ttl, 0, 255, "IP_MULTICAST_TTL, hops (1: this link only)");
  v.value("multicast_loopback", c.multicast_loopback, "IP_MULTICAST_LOOP: listeners on this host receive too");
  v.value("send_buffer_bytes", c.send_buffer_bytes, 0, kIntMax, "SO_SNDBUF, bytes; 0 = kernel default");
}

}  // namespace

void bind(ConfigVisitor& v, DaemonConfig& c) {
  v.section("process", "The process itself.", [&](ConfigVisitor& s) {
    s.value("lock_memory", c.process.lock_memory,
            "Lock memory (mlockall) so that no hot thread takes a page fault; done only with CAP_IPC_LOCK or an "
            "unlimited RLIMIT_MEMLOCK (the unit's LimitMEMLOCK=infinity), else a warning");
    s.value("batch_background_threads", c.process.batch_background_threads,
            "Run the receiver, decoder and mapping threads as SCHED_BATCH: their wake-ups then never preempt the "
            "labeller and odometry, which the pose waits for (a cut in latency; same poses)");
  });
  v.section("sensor", "The LiDAR.", [&](ConfigVisitor& s) { bind_sensor(s, c.sensor); });
  v.section("input", "Packet input and the queue to the decoder.", [&](ConfigVisitor& s) { bind_input(s, c.input); });
  v.section("decoder", "Packet decoding (drivers/velodyne, docs/velodyne.md).",
            [&](ConfigVisitor& s) { bind_decoder(s, c.decoder); });
  v.section("assembler", "Packets to scans, one per revolution.", [&](ConfigVisitor& s) { bind_assembler(s, c.assembler); });
  v.section("labels", "Point-wise semantic labels (the S in S-ALOAM).", [&](ConfigVisitor& s) {
    enum_choice(s, "source", c.labels.kind, kLabelKinds,
                "rules: the rule-based labeller; sidecar: the label file of a simulated capture; none: plain A-LOAM");
    s.value("sidecar", c.labels.sidecar, "Label sidecar for labels.source sidecar, relative to this file");
    s.value("threads", c.labels.threads, 1U, 2U,
            "labels.source rules: threads per scan (2: a helper thread names the ground while the labeller's "
            "own thread names the segments, which cuts the latency; same labels)");
    s.value("parts_deg", c.labels.parts_deg,
            "labels.source rules: the scan is labelled in parts, each an arc of azimuth from the scan's first "
            "firing, labelled with part_margin_deg of the returns either side of it: the parts before the last "
            "while the rest of the scan arrives, so that the pose waits for the last part only. Where each part "
            "ends, degrees, increasing; \"\" = the whole scan at its end. The road is seeded straight ahead and "
            "behind (with the cut behind the vehicle, 18000: 180 and 0 or 360) and grows on from a part's margins "
            "into the next part");
    s.value("part_margin_deg", c.labels.part_margin_deg, 0.0F, 90.0F,
            "labels.source rules: returns either side of a part labelled with it, degrees (a segment that reaches "
            "past them is named from the part it shows)");
    if (s.loading()) {
      try {
        labeller::parse_core_ends_deg(c.labels.parts_deg);
      } catch (const std::invalid_argument& e) {
        s.fail("parts_deg", fmt::format("'{}': {}", c.labels.parts_deg, e.what()));
      }
    }
  });
  v.section("odometry", "The method's first half: filter 1, features, scan-to-scan odometry (docs/odometry.md).",
            [&](ConfigVisitor& s) { bind_odometry(s, c.method.odometry); });
  v.section("mapping", "The method's second half: frame-to-map and filter 2, on its own thread (docs/mapping.md).",
            [&](ConfigVisitor& s) { bind_mapping(s, c.method); });
  v.section("pose", "The published pose: map correction * odometry, its covariance and flags.",
            [&](ConfigVisitor& s) { bind_pose(s, c.method.pose); });
  v.section("pipeline", "Odometry and mapping threads.", [&](ConfigVisitor& s) {
    enum_choice(s, "mode", c.pipeline.mode, kPipelineModes,
                "real-time drops scans when a stage lags; lockstep never drops (replays); auto: lockstep only for a "
                "pcap at rate max");
    s.value("scan_queue", c.pipeline.scan_queue, 1U, 64U, "Scans queued between decoder and labeller (power of two)");
    if (s.loading() && !is_power_of_two(c.pipeline.scan_queue)) s.fail("scan_queue", "must be a power of two");
    s.value("input_capacity", c.method.input_capacity, 1U, 64U,
            "Scans waiting for odometry (power of two); real time: more are dropped, the oldest first");
    if (s.loading() && !is_power_of_two(c.method.input_capacity)) s.fail("input_capacity", "must be a power of two");
    s.value("mapping_capacity", c.method.mapping_capacity, 1U, 64U,
            "Scans waiting for mapping (power of two); real time: more are dropped and poses flagged mapping-lagging");
    if (s.loading() && !is_power_of_two(c.method.mapping_capacity)) s.fail("mapping_capacity", "must be a power of two");
    s.value("result_capacity", c.method.result_capacity, 4U, 4096U,
            "Poses waiting for the publisher (power of two, more than 2 * input_capacity + 2)");
    if (s.loading() && !is_power_of_two(c.method.result_capacity)) s.fail("result_capacity", "must be a power of two");
  });
  v.section("can", "Pose frames on CAN (docs/can.md, config/saloam.dbc).", [&](ConfigVisitor& s) { bind_can(s, c); });
  v.section("udp", "Pose and status datagrams.", [&](ConfigVisitor& s) { bind_udp(s, c); });
  v.section("status", "The status report (UDP status port and the log).", [&](ConfigVisitor& s) {
    s.value("period_ms", c.status.period_ms, 100U, 60'000U, "Status report period, ms (also sent at once on a change)");
    s.value("sensor_timeout_ms", c.status.sensor_timeout_ms, 10U, 60'000U,
            "No packet for this long: the sensor is reported lost, ms");
    s.value("log_every_reports", c.status.log_every_reports, 0U, 3600U,
            "Log one status report in N (changes are always logged); 0 = only changes");
    s.value("held_pose_period_ms", c.status.held_pose_period_ms, 0U, 10'000U,
            "While the sensor is lost, the last pose is sent again this often, flagged held and sensor lost "
            "(not valid), so that consumers see why it stopped, ms; 0 = send nothing");
  });
  v.section("supervisor", "Progress checks behind the systemd watchdog.", [&](ConfigVisitor& s) {
    s.value("stall_timeout_ms", c.supervisor.stall_timeout_ms, 100U, 600'000U,
            "A stage with pending work and no progress for this long is stalled: watchdog pings stop, ms");
    s.value("tick_ms", c.supervisor.tick_ms, 5U, 1000U, "Supervisor period, ms");
  });
  v.section("map", "Map export at shutdown.", [&](ConfigVisitor& s) {
    s.value("path", c.map.path, "Map file, relative to $STATE_DIRECTORY (systemd) or the working directory");
    enum_choice(s, "format", c.map.format, kMapFormats, "Binary PCD (PCL) or binary little-endian PLY");
    s.value("save_on_shutdown", c.map.save_on_shutdown, "Save the map when stopping (SIGTERM, SIGINT, the end of a replay)");
  });
  v.section("logging", "Logging (hot threads never call the logger: they queue events).", [&](ConfigVisitor& s) {
    s.choice("level", c.logging.level, {"trace", "debug", "info", "warn", "error"}, "Lowest level logged");
    s.value("queue_messages", c.logging.queue_messages, 64U, 1U << 20,
            "Asynchronous logger queue, messages; when full the oldest is dropped");
    s.value("event_ring", c.logging.event_ring, 16U, 1U << 16,
            "Events a hot thread may queue for the log, a power of two; more are dropped and counted");
    if (s.loading() && !is_power_of_two(c.logging.event_ring)) s.fail("event_ring", "must be a power of two");
    s.value("warning_interval_s", c.logging.warning_interval_s, 0U, 3600U,
            "A repeated warning is logged at most once per interval, s (with the count of the others)");
  });
  v.section("debug", "Test-only fault injection; leave as is in service.", [&](ConfigVisitor& s) {
    enum_choice(s, "stall_stage", c.debug.stall_stage, kStallStages,
                "This stage stops making progress stall_after_s after start-up (tests the watchdog)");
    s.value("stall_after_s", c.debug.stall_after_s, 0.0, 1e6, "Seconds after start-up");
  });
}

DaemonConfig load_config(const std::filesystem::path& path) {
  auto reader = config::YamlReader::from_file(path.string());
  DaemonConfig config;
  YamlLoadVisitor visitor(reader);
  bind(visitor, config);
  reader.finish();
  config.base_dir = std::filesystem::absolute(path).parent_path();
  return config;
}

DaemonConfig parse_config(const std::string& text, const std::string& source) {
  auto reader = config::YamlReader::from_string(text, source);
  DaemonConfig config;
  YamlLoadVisitor visitor(reader);
  bind(visitor, config);
  reader.finish();
  config.base_dir = std::filesystem::current_path();
  return config;
}

void validate(const DaemonConfig& c) {
  auto fail = [](const std::string& message) { throw config::ConfigError(message); };
  if (!c.sensor.calibration.empty() && !std::filesystem::exists(resolve(c, c.sensor.calibration)))
    fail(fmt::format("sensor.calibration: '{}' does not exist", resolve(c, c.sensor.calibration).string()));
  if (!velodyne::supports_return_mode(c.sensor.model, c.sensor.return_mode))
    fail(fmt::format("sensor.return_mode: {} is not available on the {}", velodyne::to_string(c.sensor.return_mode),
                     velodyne::to_string(c.sensor.model)));
  if (c.input.kind == InputKind::kPcap) {
    if (c.input.pcap.path.empty()) fail("input.pcap.path: input.source is pcap but no capture is given");
    if (!std::filesystem::exists(resolve(c, c.input.pcap.path.string())))
      fail(fmt::format("input.pcap.path: '{}' does not exist", resolve(c, c.input.pcap.path.string()).string()));
  }
  if (!source::parse_ipv4(c.input.udp.bind_address))
    fail(fmt::format("input.udp.bind_address: '{}' is not an IPv4 address", c.input.udp.bind_address));
  if (!c.input.sensor_address.empty() && !source::parse_ipv4(c.input.sensor_address))
    fail(fmt::format("input.udp.sensor_address: '{}' is not an IPv4 address", c.input.sensor_address));
  if (!c.input.udp.multicast_group.empty()) {
    const auto group = source::parse_ipv4(c.input.udp.multicast_group);
    if (!group || (*group >> 28) != 0xE)
      fail(fmt::format("input.udp.multicast_group: '{}' is not an IPv4 multicast address (224.0.0.0/4)",
                       c.input.udp.multicast_group));
  }
  if (c.labels.kind == LabelKind::kSidecar) {
    if (c.labels.sidecar.empty()) fail("labels.sidecar: labels.source is sidecar but no sidecar file is given");
    if (!std::filesystem::exists(resolve(c, c.labels.sidecar)))
      fail(fmt::format("labels.sidecar: '{}' does not exist", resolve(c, c.labels.sidecar).string()));
    if (c.input.kind != InputKind::kPcap)
      fail("labels.source: a sidecar labels one capture; it needs input.source pcap (the live sensor has none)");
  }
  if (c.labels.kind == LabelKind::kNone && c.method.odometry.features.mode == features::FeatureMode::kSemantic)
    fail("labels.source, odometry.features.mode: semantic features need labels: use labels.source rules or "
         "odometry.features.mode geometric");
  if (c.method.result_capacity <= 2 * c.method.input_capacity + 2)
    fail("pipeline.result_capacity: must be more than 2 * pipeline.input_capacity + 2 (the publisher would make "
         "odometry wait)");
  if (c.pipeline.mode == PipelineModeChoice::kLockstep && c.input.kind == InputKind::kUdp)
    fail("pipeline.mode: lockstep waits for slow stages, which a live sensor cannot: use real-time or auto");
  if (c.can_enabled) {
    if (const auto problem = can::validate(c.can)) fail(*problem);
  }
  if (c.udp_enabled) {
    if (const auto problem = udp_pose::validate(c.udp)) fail(*problem);
  }
  if (!c.can_enabled && !c.udp_enabled) fail("can.enabled, udp.enabled: both off, the poses would go nowhere");
  if (c.status.sensor_timeout_ms >= c.supervisor.stall_timeout_ms)
    fail("status.sensor_timeout_ms: must be shorter than supervisor.stall_timeout_ms");
}

std::string default_config_yaml() {
  DaemonConfig defaults;
  DocumentedYamlVisitor visitor;
  bind(visitor, defaults);
  return "# saloamd configuration: every key with its unit and default. An absent key keeps its default;\n"
         "# unknown keys and bad values are refused at start-up, naming the key and line.\n"
         "# This file is `saloamd --print-default-config` (a test keeps the two equal).\n" +
         visitor.text();
}

std::vector<std::pair<std::string, std::string>> flatten(const DaemonConfig& config) {
  DaemonConfig copy = config;
  FlatPrintVisitor visitor;
  bind(visitor, copy);
  return visitor.entries();
}

std::filesystem::path resolve(const DaemonConfig& config, const std::string& path) {
  if (path.empty()) return {};
  const std::filesystem::path p(path);
  return p.is_absolute() || config.base_dir.empty() ? p : config.base_dir / p;
}

std::unique_ptr<labeller::RuleBasedSource> make_rule_labeller(const LabelsConfig& labels) {
  labeller::LabellerConfig config;
  config.threads = labels.threads;
  return std::make_unique<labeller::RuleBasedSource>(
      config, labeller::SectorConfig{labeller::parse_core_ends_deg(labels.parts_deg), labels.part_margin_deg});
}

}  // namespace saloam::settings
