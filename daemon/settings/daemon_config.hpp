#pragma once
// Everything saloamd can be configured with: the stages' own config structs plus the daemon's.
// config/saloamd.yaml is this struct's defaults, printed by `saloamd --print-default-config`
// (a test keeps the two equal). bind() is the one description of every key (daemon_config.cpp).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/labeller/label_source_factory.hpp"
#include "core/pipeline/pipeline.hpp"
#include "core/ring/full_policy.hpp"
#include "daemon/config/yaml_reader.hpp"
#include "daemon/settings/config_visitor.hpp"
#include "drivers/can/can_publisher.hpp"
#include "drivers/source/pcap_source.hpp"
#include "drivers/source/udp_source.hpp"
#include "drivers/udp_pose/udp_publisher.hpp"
#include "drivers/velodyne/decoder.hpp"
#include "drivers/velodyne/model.hpp"
#include "drivers/velodyne/scan_assembler.hpp"

namespace saloam::settings {

struct SensorConfig {
  velodyne::Model model = velodyne::Model::kHdl64eS2;
  velodyne::ReturnMode return_mode = velodyne::ReturnMode::kStrongest;
  /// ROS YAML or db.xml of this unit; "" = the nominal calibration of the model built into
  /// saloamd (a warning at start: a real unit needs its own file). Relative to the config file.
  std::string calibration;
};

enum class InputKind : std::uint8_t { kUdp, kPcap };

/// A replay of the daemon emulates the sensor: paced as captured unless asked otherwise.
inline source::PcapSourceConfig paced_pcap() {
  source::PcapSourceConfig config;
  config.rate = source::ReplayRate::capture();
  return config;
}

struct InputConfig {
  InputKind kind = InputKind::kUdp;
  source::UdpSourceConfig udp;        ///< live packets (source_ipv4 from `sensor_address`)
  std::string sensor_address;         ///< accept packets only from this IPv4 address; "" = any
  source::PcapSourceConfig pcap = paced_pcap();  ///< replay (path relative to the config file)
  std::uint32_t ring_packets = 8192;  ///< packets between receiver and decoder (power of two), ~2.4 s of 64E S2
  ring::FullPolicy ring_policy = ring::FullPolicy::kDropOldest;  ///< real time: which packet a full ring drops
  std::uint32_t read_timeout_ms = 50; ///< longest wait of the receiver for a packet (bounds stop and heartbeat)
};

enum class LabelKind : std::uint8_t { kNone, kRules, kSidecar };

struct LabelsConfig {
  LabelKind kind = LabelKind::kRules;
  std::string sidecar;  ///< label sidecar of a simulated capture (relative to the config file)
  std::uint32_t threads = 2;  ///< rules: threads the labeller uses (labeller::LabellerConfig::threads)
  /// rules: where each part's core ends, degrees from a scan's first firing (labeller::SectorConfig)
  std::string parts_deg = "150 310";
  float part_margin_deg = 20.0F;  ///< rules: context either side of a part's core, degrees
};

/// When the pipeline may drop scans.
enum class PipelineModeChoice : std::uint8_t {
  kAuto,      ///< lockstep for a pcap replayed at `max`, real time otherwise
  kRealTime,  ///< nobody waits: full queues drop (live sensor)
  kLockstep,  ///< nothing is dropped: stages wait for each other (deterministic replays)
};

struct PipelineSettings {
  PipelineModeChoice mode = PipelineModeChoice::kAuto;
  std::uint32_t scan_queue = 4;  ///< scans between decoder and labeller (power of two)
};

struct StatusConfig {
  std::uint32_t period_ms = 1000;         ///< status report period
  std::uint32_t sensor_timeout_ms = 200;  ///< no packet for this long: sensor lost
  std::uint32_t log_every_reports = 10;   ///< log one report in N (changes are always logged); 0 = never
  std::uint32_t held_pose_period_ms = 100;  ///< sensor lost: resend the last pose, flagged held, this often; 0 = off
};

struct SupervisorConfig {
  /// A stage with work that has not advanced for this long is stalled: watchdog pings stop.
  std::uint32_t stall_timeout_ms = 1500;
  std::uint32_t tick_ms = 20;  ///< supervisor period (signals, sensor presence, watchdog)
};

enum class MapFormatChoice : std::uint8_t { kPcd, kPly };

struct MapSaveConfig {
  std::string path = "map.pcd";  ///< relative to $STATE_DIRECTORY (systemd) or the working directory
  MapFormatChoice format = MapFormatChoice::kPcd;
  bool save_on_shutdown = false;  ///< save when stopping (the pipeline gives its map only then)
};

struct LoggingConfig {
  std::string level = "info";              ///< trace, debug, info, warn, error
  std::uint32_t queue_messages = 8192;     ///< async logger queue; full: the oldest is dropped
  std::uint32_t event_ring = 1024;         ///< per hot thread: events waiting for the log (power of two)
  std::uint32_t warning_interval_s = 10;   ///< a repeated warning is logged at most once per interval
};

/// Test-only fault injection: a stage stops making progress (no heartbeat, no output).
enum class StallStage : std::uint8_t { kNone, kReceiver, kDecoder, kLabels, kPublisher };

struct DebugConfig {
  StallStage stall_stage = StallStage::kNone;
  double stall_after_s = 0.0;  ///< seconds after start-up
};

/// The process itself.
struct ProcessConfig {
  bool lock_memory = true;  ///< mlockall where it cannot fail later (daemon/app/memory_lock.hpp)
  /// Receiver, decoder and mapping threads as SCHED_BATCH (core/parallel/background.hpp).
  bool batch_background_threads = true;
};

struct DaemonConfig {
  ProcessConfig process;
  SensorConfig sensor;
  InputConfig input;
  velodyne::DecoderConfig decoder;
  velodyne::ScanAssemblerConfig assembler;
  LabelsConfig labels;
  /// The method (core/pipeline): odometry, mapping, the published pose, queue sizes. Its `mode` is
  /// not a key: the daemon sets it from pipeline.mode and the input (run_mode).
  pipeline::PipelineConfig method;
  PipelineSettings pipeline;
  can::CanPublisherConfig can;
  bool can_enabled = true;
  udp_pose::UdpPublisherConfig udp;
  bool udp_enabled = true;
  StatusConfig status;
  SupervisorConfig supervisor;
  MapSaveConfig map;
  LoggingConfig logging;
  DebugConfig debug;
  /// Folder of the config file (relative paths in it are relative to this); not a key.
  std::filesystem::path base_dir;
};

/// Visits every key of `config` (the single description of the file).
void bind(ConfigVisitor& visitor, DaemonConfig& config);

/// Reads a config file over the defaults; throws config::ConfigError naming file, key, line.
DaemonConfig load_config(const std::filesystem::path& path);
/// The same from text (tests).
DaemonConfig parse_config(const std::string& text, const std::string& source = "<string>");
/// Checks across keys (input needs a file, ports differ, ...); throws ConfigError naming the keys.
void validate(const DaemonConfig& config);

/// The documented YAML of the defaults (config/saloamd.yaml).
std::string default_config_yaml();
/// `key.path: value` per key, for the start-up log.
std::vector<std::pair<std::string, std::string>> flatten(const DaemonConfig& config);

/// A path from the config resolved against its folder ("" stays "").
std::filesystem::path resolve(const DaemonConfig& config, const std::string& path);

/// The rule-based labeller as `labels` sets it (its threads and parts): saloamd's, and
/// saloam-run's, which gives its poses.
std::unique_ptr<labeller::RuleBasedSource> make_rule_labeller(const LabelsConfig& labels);

}  // namespace saloam::settings
