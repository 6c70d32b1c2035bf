// saloamd: Velodyne packets in (live UDP or a pcap replay), a 6-DoF pose out on CAN and UDP.
// Reads its config (config/saloamd.yaml documents every key), applies the replay options,
// checks everything, then runs until SIGTERM/SIGINT or the end of a replay.

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "core/parallel/background.hpp"
#include "daemon/app/builtin_calibration.hpp"
#include "daemon/app/daemon.hpp"
#include "daemon/app/memory_lock.hpp"
#include "daemon/app/scan_labeller.hpp"
#include "daemon/app/signals.hpp"
#include "daemon/app/thread_cpu.hpp"
#include "daemon/logging/logger.hpp"
#include "daemon/settings/daemon_config.hpp"

#ifdef SALOAM_JEMALLOC
// jemalloc's options, read at its start: freed pages are kept for reuse, never handed back to
// the kernel (by default jemalloc returns them after 10 s). saloamd locks its memory
// (memory_lock.hpp), and the kernel refuses to drop a locked page (madvise: EINVAL): each
// attempt was a wasted system call on the thread that freed, odometry's, mapping's or the
// labeller's, about 35 a second in a replay at --rate max (strace). Without the lock the pages
// stay too: a steady pipeline needs the same memory from scan to scan.
extern "C" {
const char* malloc_conf = "dirty_decay_ms:-1,muzzy_decay_ms:-1";  // name and type: jemalloc's
}
#endif

namespace {

using namespace saloam;

constexpr const char* kDefaultConfig = "/etc/saloam/saloamd.yaml";

struct Options {
  std::string config = kDefaultConfig;
  std::string pcap;
  std::string rate;
  std::string labels;
  bool check_config = false;
  bool print_default_config = false;
};

// The config file and the command line, checked. Throws config::ConfigError.
settings::DaemonConfig effective_config(const Options& options, bool config_given) {
  settings::DaemonConfig config;
  if (config_given || std::filesystem::exists(options.config)) {
    config = settings::load_config(options.config);
  } else {
    config.base_dir = std::filesystem::current_path();  // no file: the built-in defaults
  }
  if (!options.pcap.empty()) {
    config.input.kind = settings::InputKind::kPcap;
    config.input.pcap.path = std::filesystem::absolute(options.pcap);
  }
  if (!options.rate.empty()) {
    const auto rate = source::ReplayRate::parse(options.rate);
    if (!rate) throw config::ConfigError("--rate '" + options.rate + "': not capture, max or a positive factor");
    config.input.pcap.rate = *rate;
  }
  if (options.labels == "rules") {
    config.labels.kind = settings::LabelKind::kRules;
  } else if (options.labels == "none") {
    config.labels.kind = settings::LabelKind::kNone;
    config.method.odometry.features.mode = features::FeatureMode::kGeometric;  // no labels: A-LOAM's features
  } else if (!options.labels.empty()) {
    config.labels.kind = settings::LabelKind::kSidecar;
    config.labels.sidecar = std::filesystem::absolute(options.labels).string();
  }
  settings::validate(config);
  return config;
}

void print_config(const settings::DaemonConfig& config, std::FILE* out) {
  for (const auto& [key, value] : settings::flatten(config)) std::fprintf(out, "%s: %s\n", key.c_str(), value.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"saloamd " SALOAM_VERSION ": LiDAR odometry daemon (S-ALOAM). Velodyne HDL-64E packets in (live UDP or "
               "a pcap replay), 6-DoF pose out on CAN and UDP, status at 1 Hz, systemd notify and watchdog.",
               "saloamd"};
  Options options;
  auto* config_option =
      app.add_option("-c,--config", options.config,
                     "config file (every key: config/saloamd.yaml); the default path may be absent (built-in defaults)")
          ->capture_default_str();
  app.add_option("--pcap", options.pcap, "replay this capture instead of the live sensor (input.source pcap)")
      ->check(CLI::ExistingFile);
  app.add_option("--rate", options.rate, "replay speed: capture (default), max (nothing dropped) or a factor such as 2");
  app.add_option("--labels", options.labels, "label source: SIDECAR file, rules or none (labels.source)");
  app.add_flag("--check-config", options.check_config,
               "check the config (keys, values, files, calibration), print the effective config, and exit");
  app.add_flag("--print-default-config", options.print_default_config,
               "print the documented default config (config/saloamd.yaml) and exit");
  app.set_version_flag("--version", "saloamd " SALOAM_VERSION);
  CLI11_PARSE(app, argc, argv);

  if (options.print_default_config) {
    std::fputs(settings::default_config_yaml().c_str(), stdout);
    return 0;
  }
  settings::DaemonConfig config;
  try {
    config = effective_config(options, config_option->count() > 0);
    if (options.check_config) {
      (void)app::load_sensor_calibration(config.sensor.model, settings::resolve(config, config.sensor.calibration));
      (void)app::make_scan_labeller(config);
      print_config(config, stdout);
      std::printf("saloamd: config OK\n");
      return 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "saloamd: %s\n", e.what());
    return 2;
  }

  // Before any thread exists: the signals go to the signalfd, the threads inherit the mask.
  app::block_daemon_signals();
  app::name_this_thread("saloam-logger");  // the logger's worker inherits it
  logging::start_logger({config.logging.level, config.logging.queue_messages, "saloamd"});
  app::name_this_thread("saloamd");
  int status = 0;
  try {
    spdlog::info("saloamd {} starting, config {}", SALOAM_VERSION,
                 config_option->count() > 0 || std::filesystem::exists(options.config) ? options.config
                                                                                       : "(built-in defaults)");
    // The effective config, one line per section ("config can: enabled=true interface=\"can0\" ...").
    std::string section, line;
    for (const auto& [key, value] : settings::flatten(config)) {
      const std::string head = key.substr(0, key.find('.'));
      if (head != section && !line.empty()) {
        spdlog::info("config {}:{}", section, line);
        line.clear();
      }
      section = head;
      line += fmt::format(" {}={}", key.substr(head.size() + 1), value);
    }
    if (!line.empty()) spdlog::info("config {}:{}", section, line);
    if (config.process.lock_memory) {
      const app::MemoryLock lock = app::lock_memory();
      if (lock.locked) {
        spdlog::info("{}", lock.message);
      } else {
        spdlog::warn("{}", lock.message);
      }
    }
    parallel::set_background_scheduling(config.process.batch_background_threads);
    app::Daemon daemon(config);
    status = daemon.run();
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    status = 1;
  }
  logging::stop_logger();
  return status;
}
