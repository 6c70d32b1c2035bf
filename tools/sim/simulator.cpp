#include "tools/sim/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "drivers/source/pcap_writer.hpp"
#include "drivers/velodyne/decoder.hpp"
#include "drivers/velodyne/scan_assembler.hpp"
#include "tools/sim/raycast/embree_world.hpp"
#include "tools/sim/raycast/worker_pool.hpp"
#include "tools/sim/window_rays.hpp"
#include "tools/sim/world_streamer.hpp"
#include "tools/sim/world/random.hpp"

namespace saloam::sim {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Whether the scan assembler cuts between two consecutive firing azimuths (its rule).
bool crosses(std::uint16_t previous, std::uint16_t current, std::uint16_t cut) {
  const int turn = 36000;
  const int before = (previous - cut + turn) % turn, after = (current - cut + turn) % turn;
  return after < before && before - after > turn / 2;
}

// Packets [0, end): from the path start to the last whole revolution before the path end
// (the packet before the last cut crossing).
std::uint64_t end_of_drive(const Sensor& sensor, const WindowRays& rays, double end_s, std::uint16_t cut) {
  const auto& schedule = sensor.schedule();
  const int fpp = schedule.firings_per_packet();
  std::int64_t last_laser_ns = 0;
  for (int b = 0; b < velodyne::kBlocksPerPacket; ++b) {
    for (int c = 0; c < velodyne::kChannelsPerBlock; ++c) last_laser_ns = std::max(last_laser_ns, schedule.time_from_stamp_ns(b, c));
  }
  std::uint64_t end = 0;
  while (rays.sim_time(sensor.stamp_ns(end) + last_laser_ns) <= end_s) ++end;
  for (std::uint64_t p = end; p-- > 1;) {
    for (int f = 0; f < fpp; ++f) {
      const std::uint16_t previous = f == 0 ? sensor.azimuth_cdeg(p - 1, fpp - 1) : sensor.azimuth_cdeg(p, f - 1);
      if (crosses(previous, sensor.azimuth_cdeg(p, f), cut)) return p;
    }
  }
  return end;
}

}  // namespace

DriveSimulator::DriveSimulator(SimulatorConfig config) : config_(std::move(config)) {}

SimulationSummary DriveSimulator::run(const OutputConfig& output, const std::function<void(const Progress&)>& progress) {
  const auto start = Clock::now();
  const Scene scene(config_.scene);
  Sensor sensor(config_.sensor);
  ReturnModelConfig returns = config_.returns;
  returns.seed = hash_key(config_.scene.seed, 0x5E45);
  EmbreeWorld world(config_.threads, config_.motion_steps);
  WorkerPool pool(config_.threads);
  WorldStreamer streamer(scene, world, pool, config_.load_radius_m);
  WindowRays rays(scene, sensor, returns, EgoBody{config_.ego_body, config_.scene.path.mount_height_m});

  const int fpp = sensor.schedule().firings_per_packet();
  const std::uint64_t end_packet = end_of_drive(sensor, rays, scene.end_s(), config_.cut_azimuth_cdeg);
  if (end_packet < 2) throw std::invalid_argument("simulator: the path is too short for one revolution");

  ScanOutputConfig scan_config = output.scans;
  if (scan_config.labels.empty()) scan_config.labels = sidecar_path_for(output.pcap);
  scan_config.cut_azimuth_cdeg = config_.cut_azimuth_cdeg;
  scan_config.dual_return = config_.sensor.return_mode == velodyne::ReturnMode::kDual;
  ScanOutputs outputs(scan_config, sensor, [&](std::int64_t device_ns) { return scene.path().pose(rays.sim_time(device_ns)); });

  velodyne::Decoder decoder(config_.sensor.model, config_.sensor.return_mode, sensor.calibration());
  velodyne::PacketCounters counters;
  velodyne::ScanAssemblerConfig assembler_config;
  assembler_config.cut_azimuth_cdeg = config_.cut_azimuth_cdeg;
  velodyne::ScanAssembler assembler(assembler_config, [&](Scan&& scan) { outputs.on_scan(std::move(scan)); });
  source::PcapWriter pcap(output.pcap);

  SimulationSummary summary;
  summary.actors_planned = scene.actors().size();
  for (const auto& a : scene.actors()) ++summary.actors_by_role[a.role];
  summary.objects = scene.plan().objects.size();
  const double revolution_s = 60.0 / config_.sensor.rpm;
  const std::size_t window = config_.window_packets > 0
                                 ? static_cast<std::size_t>(config_.window_packets)
                                 : static_cast<std::size_t>(std::ceil(revolution_s * 1e9 / static_cast<double>(sensor.packet_period_ns())));
  std::vector<PacketWork> work;
  velodyne::RawPacket raw;
  auto decoded = std::make_unique<velodyne::DecodedPacket>();
  auto last_progress = Clock::now();
  const auto loop_start = Clock::now();
  for (std::uint64_t first = 0; first < end_packet; first += window) {
    const std::size_t count = static_cast<std::size_t>(std::min<std::uint64_t>(window, end_packet - first));
    const double t_begin = rays.sim_time(sensor.firing_ns(first, 0));
    const double t_end = rays.sim_time(sensor.stamp_ns(first + count - 1));
    streamer.update(t_begin, t_end);
    summary.max_triangles = std::max(summary.max_triangles, world.triangle_count());
    summary.rays += rays.run(first, count, t_begin, t_end, world, pool, work);
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint64_t p = first + i;
      sensor.encoder().encode(std::span(work[i].firings.data(), static_cast<std::size_t>(fpp)), sensor.stamp_us(p), raw);
      raw.host_stamp_ns = output.epoch_hour_ns + sensor.stamp_ns(p);
      raw.index = p + 1;
      pcap.write_udp(raw.host_stamp_ns, output.sensor, output.destination, std::span(raw.payload.data(), raw.size));
      outputs.add_packet(p, work[i].labels);
      outputs.set_current_packet(p);
      decoder.decode(raw, *decoded, counters);
      assembler.push(*decoded, counters);
    }
    summary.packets += count;
    if (progress && seconds_since(last_progress) > 1.0) {
      last_progress = Clock::now();
      progress({t_end - scene.start_s(), scene.end_s() - scene.start_s(), outputs.statistics().scans,
                static_cast<double>(summary.rays) / seconds_since(loop_start), world.tile_keys().size(),
                streamer.active_actors(), world.triangle_count()});
    }
  }
  assembler.finish();
  pcap.close();
  outputs.finish();
  if (counters.accepted.load() != summary.packets) {
    throw std::logic_error("simulator: our decoder rejected " + std::to_string(summary.packets - counters.accepted.load()) +
                           " of the packets it encoded");
  }
  summary.scans = outputs.statistics();
  summary.simulated_s = rays.sim_time(sensor.stamp_ns(end_packet - 1)) - scene.start_s();
  summary.wall_s = seconds_since(start);
  return summary;
}

}  // namespace saloam::sim
