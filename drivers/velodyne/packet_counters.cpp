#include "drivers/velodyne/packet_counters.hpp"

#include <fmt/format.h>

namespace saloam::velodyne {

bool none_decoded(const PacketCounters& counters) {
  const std::uint64_t rejected = counters.wrong_size.load() + counters.bad_bank_id.load() + counters.bad_azimuth.load();
  return counters.accepted.load() == 0 && rejected > 0;
}

std::string wrong_model_hint(const PacketCounters& counters, Model model, std::string_view option) {
  if (!none_decoded(counters)) return {};
  return fmt::format("none decoded as {}: is {} the sensor's?", to_string(model), option);
}

}  // namespace saloam::velodyne
