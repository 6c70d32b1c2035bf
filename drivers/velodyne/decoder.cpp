#include "drivers/velodyne/decoder.hpp"

#include <fmt/format.h>

#include <cmath>

namespace saloam::velodyne {

namespace {

std::array<FiringSchedule, 3> make_schedules(Model model) {
  // Slots for modes the model lacks hold the strongest-return schedule; they are never used.
  const auto schedule_for = [model](ReturnMode mode) {
    return FiringSchedule(model, supports_return_mode(model, mode) ? mode : ReturnMode::kStrongest);
  };
  return {schedule_for(ReturnMode::kStrongest), schedule_for(ReturnMode::kLast), schedule_for(ReturnMode::kDual)};
}

const Calibration& checked(const Calibration& calibration, Model model) {
  if (calibration.laser_count() != laser_count(model)) {
    throw CalibrationError(fmt::format("{}: {} lasers, but the {} has {}", calibration.source,
                                       calibration.laser_count(), to_string(model), laser_count(model)));
  }
  return calibration;
}

/// One block's returns, computed for all 32 channels before the empty ones are dropped: the
/// branch-free loop lets the compiler vectorise it.
struct BlockScratch {
  alignas(64) std::array<std::uint16_t, kChannelsPerBlock> raw;
  alignas(64) std::array<std::uint8_t, kChannelsPerBlock> raw_intensity;
  alignas(64) std::array<float, kChannelsPerBlock> cos_az, sin_az, x, y, z, range, intensity;
};

template <bool kPerChannelAzimuth>
void compute_block(const LaserTable& bank, float cos_az, float sin_az, float resolution, BlockScratch& s) {
  for (std::size_t c = 0; c < kChannelsPerBlock; ++c) {
    const PointXyz p = compute_point(bank, c, kPerChannelAzimuth ? s.cos_az[c] : cos_az,
                                     kPerChannelAzimuth ? s.sin_az[c] : sin_az, resolution, s.raw[c]);
    s.x[c] = p.x_m;
    s.y[c] = p.y_m;
    s.z[c] = p.z_m;
    s.range[c] = p.range_m;
    s.intensity[c] = compute_intensity(bank, c, s.raw_intensity[c], s.raw[c]);
  }
}

// Azimuth steps larger than this between consecutive firings are not rotation (lost packets,
// a wrap of a stopped head): the VLP-16 interpolation then reuses the previous step.
constexpr int kMaxPlausibleStepCdeg = 500;

}  // namespace

Decoder::Decoder(Model model, ReturnMode mode, const Calibration& calibration, const DecoderConfig& config)
    : model_(model),
      mode_(mode),
      config_(config),
      geometry_(checked(calibration, model), config.intensity),
      schedules_(make_schedules(model)),
      status_(model) {
  require_return_mode(model, mode);
  const FiringSchedule& layout = schedules_[0];
  for (int b = 0; b < 2; ++b) {
    std::array<std::uint8_t, kChannelsPerBlock> lasers{};
    for (int c = 0; c < kChannelsPerBlock; ++c) lasers[static_cast<std::size_t>(c)] = layout.channel(b, c).laser;
    bank_tables_[layout.block(b).bank_id == kLowerBankId ? 1 : 0] =
        reorder_rows(geometry_.table(), lasers.data(), kChannelsPerBlock);
  }
}

// Real HDL-32E and VLP-16 captures write 0 deg as 36000 now and then (one block per capture in
// ../shared/data); the ROS driver takes azimuths modulo 36000. Beyond 36000 is corruption.
static std::uint16_t block_azimuth(const std::uint8_t* block) {
  const std::uint16_t raw = load_u16(block + 2);
  return raw == kAzimuthUnitsPerTurn ? 0 : raw;
}

PacketStatus Decoder::validate(const std::uint8_t* payload, const FiringSchedule& schedule) const {
  for (int b = 0; b < kBlocksPerPacket; ++b) {
    const std::uint8_t* block = payload + b * kBlockBytes;
    if (load_u16(block) != schedule.block(b).bank_id) return PacketStatus::kBadBankId;
    if (load_u16(block + 2) > kAzimuthUnitsPerTurn) return PacketStatus::kBadAzimuth;
  }
  return PacketStatus::kAccepted;
}

PacketStatus Decoder::decode(const RawPacket& packet, DecodedPacket& out, PacketCounters& counters) {
  out.point_count = 0;
  out.firing_count = 0;
  out.host_stamp_ns = packet.host_stamp_ns;
  out.index = packet.index;
  if (packet.size != kPacketBytes) {
    PacketCounters::bump(counters.wrong_size);
    return PacketStatus::kWrongSize;
  }
  const std::uint8_t* payload = packet.payload.data();
  ReturnMode mode = mode_;
  if (!is_hdl64e(model_) && config_.follow_packet_return_mode) {
    switch (payload[kFactoryOffset]) {
      case kReturnByteStrongest: mode = ReturnMode::kStrongest; break;
      case kReturnByteLast: mode = ReturnMode::kLast; break;
      case kReturnByteDual: mode = ReturnMode::kDual; break;
      default: break;
    }
  }
  const FiringSchedule& schedule = schedules_[static_cast<std::size_t>(mode)];
  const PacketStatus status = validate(payload, schedule);
  if (status != PacketStatus::kAccepted) {
    PacketCounters::bump(status == PacketStatus::kBadBankId ? counters.bad_bank_id : counters.bad_azimuth);
    return status;
  }
  out.device_stamp_us = load_u32(payload + kStampOffset);
  out.first_firing_offset_ns = schedule.first_firing_offset_ns();
  out.return_mode = mode;
  decode_points(payload, schedule, out);
  PacketCounters::bump(counters.accepted);

  if (is_hdl64e(model_) && status_.feed(payload[kFactoryOffset], payload[kFactoryOffset + 1]) &&
      config_.follow_status_return_mode) {
    ReturnMode stated = mode_;
    if (return_mode_of_record(status_.record_bytes()[kUnitRecordReturnModeOffset], stated) &&
        supports_return_mode(model_, stated)) {
      mode_ = stated;  // from the next packet on
    }
  }
  return PacketStatus::kAccepted;
}

void Decoder::decode_points(const std::uint8_t* payload, const FiringSchedule& schedule, DecodedPacket& out) const {
  const float resolution = geometry_.distance_resolution_m();
  const float min_range = config_.min_range_m;
  const float max_range = config_.max_range_m;
  const bool interpolate = model_ == Model::kVlp16;
  const int blocks_per_firing = schedule.blocks_per_firing();
  BlockScratch s;
  int previous_step = 0;
  std::uint16_t n = 0;
  for (int b = 0; b < kBlocksPerPacket; ++b) {
    const BlockSlot& slot = schedule.block(b);
    const std::uint8_t* block = payload + b * kBlockBytes;
    const std::uint16_t azimuth = block_azimuth(block);
    DecodedFiring& firing = out.firings[slot.firing];
    if (slot.block_in_firing == 0) {
      firing.azimuth_cdeg = azimuth;
      firing.time_offset_ns = slot.firing * schedule.firing_period_ns();
      firing.first_point = n;
    }
    for (std::size_t c = 0; c < kChannelsPerBlock; ++c) {
      s.raw[c] = load_u16(block + 4 + 3 * c);
      s.raw_intensity[c] = block[4 + 3 * c + 2];
    }
    const LaserTable& bank = bank_tables_[slot.bank_id == kLowerBankId ? 1 : 0];
    if (interpolate) {
      // VLP-16 (ROS unpack_vlp16): each laser's azimuth advances towards the next firing's
      // azimuth in proportion to its firing time within the block.
      int step = previous_step;
      const int next = b + blocks_per_firing;
      if (next < kBlocksPerPacket) {
        step = (block_azimuth(payload + next * kBlockBytes) - azimuth + kAzimuthUnitsPerTurn) % kAzimuthUnitsPerTurn;
        if (step > kMaxPlausibleStepCdeg) step = previous_step;
        previous_step = step;
      }
      for (int c = 0; c < kChannelsPerBlock; ++c) {
        const std::uint32_t in_firing_ns = schedule.channel(b, c).time_offset_ns - firing.time_offset_ns;
        const auto shift = static_cast<int>(std::lround(step * static_cast<double>(in_firing_ns) /
                                                        static_cast<double>(schedule.firing_period_ns())));
        const auto az = static_cast<std::uint16_t>((azimuth + shift) % kAzimuthUnitsPerTurn);
        s.cos_az[static_cast<std::size_t>(c)] = geometry_.cos_azimuth(az);
        s.sin_az[static_cast<std::size_t>(c)] = geometry_.sin_azimuth(az);
      }
      compute_block<true>(bank, 0.0F, 0.0F, resolution, s);
    } else {
      compute_block<false>(bank, geometry_.cos_azimuth(azimuth), geometry_.sin_azimuth(azimuth), resolution, s);
    }
    const std::uint8_t* partner =
        slot.return_id == ReturnId::kStrongest ? payload + slot.partner_block * kBlockBytes : nullptr;
    for (std::size_t c = 0; c < kChannelsPerBlock; ++c) {
      // Zero distance = no return; disabled lasers and out-of-range returns are dropped.
      if (s.raw[c] == 0 || !bank.enabled[c] || !(s.range[c] >= min_range && s.range[c] <= max_range)) continue;
      const ChannelSlot& ch = schedule.channel(b, static_cast<int>(c));
      LidarPoint& point = out.points[n++];
      point.x_m = s.x[c];
      point.y_m = s.y[c];
      point.z_m = s.z[c];
      point.range_m = s.range[c];
      point.intensity = s.intensity[c];
      point.time_offset_ns = ch.time_offset_ns;
      point.azimuth_cdeg = azimuth;
      point.packet = 0;
      point.laser_id = ch.laser;
      point.ring = bank.ring[c];
      point.block = static_cast<std::uint8_t>(b);
      point.channel = static_cast<std::uint8_t>(c);
      point.return_id = slot.return_id;
      point.flags = 0;
      if (partner != nullptr) {
        const std::uint8_t* other = partner + 4 + 3 * c;
        if (load_u16(other) == s.raw[c] && other[2] == s.raw_intensity[c]) point.flags = kPointDuplicateReturn;
      }
    }
    firing.point_count = static_cast<std::uint16_t>(n - firing.first_point);
  }
  out.point_count = n;
  out.firing_count = static_cast<std::uint8_t>(schedule.firings_per_packet());
}

}  // namespace saloam::velodyne
