#include "tools/listen/candump_checker.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <set>

#include <fmt/format.h>

#include "drivers/can/candump_log.hpp"
#include "drivers/can/e2e.hpp"
#include "drivers/can/pose_frames.hpp"

namespace saloam::listen {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// The decoded signals of one frame.
using Values = std::map<std::string, double>;

struct PendingPose {
  int counter = -1;
  std::set<std::string> messages;
  Values values;
};

double get(const Values& v, const char* name) {
  const auto it = v.find(name);
  return it == v.end() ? 0.0 : it->second;
}

PoseEstimate to_pose(const Values& v) {
  PoseEstimate pose;
  pose.scan_sequence = static_cast<std::uint64_t>(get(v, "PoseSeq"));
  pose.sensor_stamp_ns = static_cast<std::int64_t>(get(v, "SensorTime")) * 1000;
  pose.T_world_lidar.translation() = Eigen::Vector3d(get(v, "PosX"), get(v, "PosY"), get(v, "PosZ"));
  pose.T_world_lidar.linear() = (Eigen::AngleAxisd(get(v, "Yaw") * kDegToRad, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(get(v, "Pitch") * kDegToRad, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(get(v, "Roll") * kDegToRad, Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
  pose.v_world_mps = Eigen::Vector3d(get(v, "VelX"), get(v, "VelY"), get(v, "VelZ"));
  pose.w_lidar_radps = Eigen::Vector3d(get(v, "RateX"), get(v, "RateY"), get(v, "RateZ")) * kDegToRad;
  const char* status_bits[] = {"PoseValid", "MapCorrected", "Degenerate", "PoseHeld", "SensorLost", "MappingLagging"};
  const char* degen_bits[] = {"DegenX", "DegenY", "DegenZ", "DegenRoll", "DegenPitch", "DegenYaw"};
  for (int i = 0; i < 6; ++i) {
    if (get(v, status_bits[i]) != 0.0) pose.status |= 1u << i;
    if (get(v, degen_bits[i]) != 0.0) pose.degenerate_axes = static_cast<std::uint8_t>(pose.degenerate_axes | 1u << i);
  }
  pose.label_source = static_cast<LabelSource>(static_cast<int>(get(v, "LabelSource")) & 3);
  return pose;
}

// Checks the E2E fields of `frame` against `message`'s profile; returns the counter or -1.
int check_e2e(const can::DbcMessage& message, const can::CanFrame& frame, ListenOutput& out, int line_number) {
  const auto data = std::span<const std::uint8_t>(frame.data).first(frame.length);
  if (!message.e2e_data_id) return -1;
  if (message.e2e_profile == "P01") {
    const std::uint8_t want = can::e2e_p01_crc(data, *message.e2e_data_id);
    if (data[0] != want) {
      ++out.totals.crc_errors;
      out.problem(fmt::format("line {}: {} CRC-8 0x{:02X}, expected 0x{:02X}", line_number, message.name, data[0], want));
    }
    return can::e2e_p01_counter(data);
  }
  if (message.e2e_profile == "P05") {
    const std::uint16_t want = can::e2e_p05_crc(data, *message.e2e_data_id);
    const auto got = static_cast<std::uint16_t>(data[0] | data[1] << 8);
    if (got != want) {
      ++out.totals.crc_errors;
      out.problem(fmt::format("line {}: {} CRC-16 0x{:04X}, expected 0x{:04X}", line_number, message.name, got, want));
    }
    return can::e2e_p05_counter(data);
  }
  return -1;
}

}  // namespace

bool check_candump(const std::filesystem::path& log, const can::Dbc& dbc, ListenOutput& out) {
  std::ifstream in(log);
  if (!in) {
    fmt::print(stderr, "saloam-listen: error: --candump {}: cannot open\n", log.string());
    return false;
  }
  std::size_t classic_messages = 0;  // messages of one classic pose: the P01 messages of the DBC
  for (const auto& m : dbc.messages) classic_messages += m.e2e_profile == "P01" ? 1 : 0;

  std::map<std::uint32_t, SequenceTracker> counters;  // per CAN id
  std::map<std::string, PendingPose> pending;          // classic poses being assembled, per interface
  std::string line;
  int line_number = 0;
  auto flush_incomplete = [&](PendingPose& p, const std::string& interface) {
    if (p.counter >= 0 && !p.messages.empty()) {
      ++out.totals.incomplete;
      out.problem(fmt::format("{}: pose with counter {} has {} of {} frames", interface, p.counter, p.messages.size(),
                              classic_messages));
    }
    p = PendingPose{};
  };
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    std::string error;
    const auto logged = can::parse_candump_line(line, error);
    if (!logged) {
      ++out.totals.malformed;
      out.problem(fmt::format("{}:{}: {}", log.string(), line_number, error));
      continue;
    }
    const can::DbcMessage* message = logged->extended || logged->error_frame ? nullptr : dbc.message(logged->frame.id);
    if (!message) {
      ++out.totals.foreign;
      continue;
    }
    const auto& frame = logged->frame;
    if (frame.length != message->size || frame.fd != message->fd) {
      ++out.totals.malformed;
      out.problem(fmt::format("line {}: {} has {} bytes{}, the DBC says {}{}", line_number, message->name, frame.length,
                              frame.fd ? " (FD)" : "", message->size, message->fd ? " (FD)" : ""));
      continue;
    }
    const int counter = check_e2e(*message, frame, out, line_number);
    if (counter >= 0) {
      auto& tracker = counters.try_emplace(frame.id, message->e2e_profile == "P05" ? 256 : can::kP01CounterModulo)
                          .first->second;
      if (const auto skipped = tracker.observe(static_cast<std::uint64_t>(counter))) {
        ++out.totals.sequence_gaps;
        out.problem(fmt::format("line {}: {} alive counter {} skipped {}", line_number, message->name, counter, skipped));
      }
    }
    Values values;
    for (const auto& signal : message->signals) values[signal.name] = signal.physical(std::span(frame.data).first(frame.length));

    if (message->fd) {
      out.pose(logged->interface.c_str(), static_cast<std::uint64_t>(counter), to_pose(values));
      continue;
    }
    PendingPose& p = pending[logged->interface];
    if (p.counter != counter || p.messages.count(message->name)) flush_incomplete(p, logged->interface);
    p.counter = counter;
    p.messages.insert(message->name);
    for (auto& [name, value] : values) p.values[name] = value;
    if (p.messages.size() == classic_messages) {
      // PoseSeq carries only the low 16 bits on classic CAN.
      out.pose(logged->interface.c_str(), static_cast<std::uint64_t>(counter), to_pose(p.values));
      p = PendingPose{};
    }
  }
  for (auto& [interface, p] : pending) flush_incomplete(p, interface);
  for (const auto& [id, tracker] : counters) {
    out.totals.lost += tracker.lost();
    out.totals.out_of_order += tracker.out_of_order();
  }
  return true;
}

}  // namespace saloam::listen
