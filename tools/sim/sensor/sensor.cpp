#include "tools/sim/sensor/sensor.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#ifndef SALOAM_CONFIG_DIR
#define SALOAM_CONFIG_DIR "config"
#endif

namespace saloam::sim {

std::filesystem::path nominal_calibration_path(velodyne::Model model) {
  const char* name = model == velodyne::Model::kHdl64eS3 ? "hdl64e_s3_nominal.yaml" : "hdl64e_s2_nominal.yaml";
  return std::filesystem::path(SALOAM_CONFIG_DIR) / "calibration" / name;
}

Sensor::Sensor(const SensorConfig& config) : config_(config) {
  if (!velodyne::is_hdl64e(config.model)) {
    throw std::invalid_argument("simulator: sensor model '" + std::string(velodyne::to_string(config.model)) +
                                "' is not simulated (only the HDL-64E S2, S2.1 and S3)");
  }
  velodyne::require_return_mode(config.model, config.return_mode);
  if (!(config.rpm >= 300.0 && config.rpm <= 1200.0)) {
    throw std::invalid_argument(fmt::format("simulator: rpm {} is outside the HDL-64E's 300..1200", config.rpm));
  }
  const auto path = config.calibration.empty() ? nominal_calibration_path(config.model) : config.calibration;
  calibration_ = velodyne::load_calibration(path);
  if (calibration_.laser_count() != 64) {
    throw velodyne::CalibrationError(path.string() + ": has " + std::to_string(calibration_.laser_count()) +
                                     " lasers, the HDL-64E has 64");
  }
  geometry_ = std::make_unique<velodyne::SensorGeometry>(calibration_);
  encoder_ = std::make_unique<velodyne::PacketEncoder>(config.model, config.return_mode, calibration_);
  packet_period_ns_ = static_cast<std::int64_t>(schedule().firing_period_ns()) * schedule().firings_per_packet();
}

std::int64_t Sensor::stamp_ns(std::uint64_t p) const {
  const std::int64_t exact = config_.start_device_ns + static_cast<std::int64_t>(p) * packet_period_ns_;
  return (exact + 500) / 1000 * 1000;  // the packet carries whole microseconds
}

std::uint32_t Sensor::stamp_us(std::uint64_t p) const {
  return static_cast<std::uint32_t>((stamp_ns(p) / 1000) % velodyne::kMicrosecondsPerHour);
}

std::int64_t Sensor::firing_ns(std::uint64_t p, int f) const {
  return stamp_ns(p) + schedule().first_firing_offset_ns() + static_cast<std::int64_t>(f) * schedule().firing_period_ns();
}

std::uint16_t Sensor::azimuth_cdeg(std::uint64_t p, int f) const {
  // Degrees turned since the first firing; integer arithmetic on ns keeps it exact.
  const std::int64_t since_ns = firing_ns(p, f) - firing_ns(0, 0);
  const double turned_deg = static_cast<double>(since_ns) * 1e-9 * config_.rpm * 6.0;
  const double azimuth = std::fmod(config_.start_azimuth_deg + turned_deg, 360.0);
  const auto cdeg = static_cast<long>(std::floor(azimuth * 100.0));
  return static_cast<std::uint16_t>(((cdeg % 36000) + 36000) % 36000);
}

std::uint64_t Sensor::packet_at(std::int64_t device_ns) const {
  if (device_ns <= config_.start_device_ns) return 0;
  auto p = static_cast<std::uint64_t>((device_ns - config_.start_device_ns) / packet_period_ns_);
  while (stamp_ns(p) < device_ns) ++p;
  return p;
}

}  // namespace saloam::sim
