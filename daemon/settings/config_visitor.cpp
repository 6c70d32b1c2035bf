#include "daemon/settings/config_visitor.hpp"

#include <fmt/format.h>

namespace saloam::settings {

void range_gate(ConfigVisitor& v, float& min_range_m, float min_low, float min_high, std::string_view min_doc,
                float& max_range_m, float max_low, float max_high, std::string_view max_doc) {
  v.value("min_range_m", min_range_m, min_low, min_high, min_doc);
  v.value("max_range_m", max_range_m, max_low, max_high, max_doc);
  if (v.loading() && max_range_m <= min_range_m) {
    v.fail("max_range_m", fmt::format("{} m is not beyond min_range_m ({} m): the gate would keep nothing", max_range_m,
                                      min_range_m));
  }
}

}  // namespace saloam::settings
