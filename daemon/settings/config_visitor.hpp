#pragma once
// One description of the daemon's configuration, walked by several visitors: the YAML reader
// (config file -> structs), the printer (structs -> the documented YAML of config/saloamd.yaml
// and the effective config logged at start). A key exists in all of them or in none, so the
// shipped file, the reader and the log cannot drift apart.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace saloam::settings {

class ConfigVisitor {
 public:
  virtual ~ConfigVisitor() = default;

  /// True while reading a file: bind functions then convert the text values they visited.
  virtual bool loading() const = 0;

  // Every key has a one-line doc; its unit is in the key name (`_ms`, `_m`) or in the doc.
  virtual void value(std::string_view key, bool& v, std::string_view doc) = 0;
  virtual void value(std::string_view key, std::string& v, std::string_view doc) = 0;
  virtual void value(std::string_view key, int& v, int min, int max, std::string_view doc) = 0;
  virtual void value(std::string_view key, std::uint16_t& v, std::uint16_t min, std::uint16_t max,
                     std::string_view doc) = 0;
  virtual void value(std::string_view key, std::uint32_t& v, std::uint32_t min, std::uint32_t max,
                     std::string_view doc) = 0;
  virtual void value(std::string_view key, std::uint64_t& v, std::uint64_t min, std::uint64_t max,
                     std::string_view doc) = 0;
  virtual void value(std::string_view key, float& v, float min, float max, std::string_view doc) = 0;
  virtual void value(std::string_view key, double& v, double min, double max, std::string_view doc) = 0;
  /// A string that must be one of `choices`.
  virtual void choice(std::string_view key, std::string& v, const std::vector<std::string>& choices,
                      std::string_view doc) = 0;
  /// A nested mapping.
  virtual void section(std::string_view key, std::string_view doc, const std::function<void(ConfigVisitor&)>& body) = 0;
  /// Refuses the value of `key` (a check across keys, or a conversion): throws ConfigError.
  [[noreturn]] virtual void fail(std::string_view key, const std::string& message) const = 0;
};

/// The overrides every visitor declares (yaml_visitors.hpp).
#define SALOAM_CONFIG_VISITOR_OVERRIDES                                                                         \
  void value(std::string_view key, bool& v, std::string_view doc) override;                                  \
  void value(std::string_view key, std::string& v, std::string_view doc) override;                           \
  void value(std::string_view key, int& v, int min, int max, std::string_view doc) override;                 \
  void value(std::string_view key, std::uint16_t& v, std::uint16_t min, std::uint16_t max, std::string_view doc) \
      override;                                                                                               \
  void value(std::string_view key, std::uint32_t& v, std::uint32_t min, std::uint32_t max, std::string_view doc) \
      override;                                                                                               \
  void value(std::string_view key, std::uint64_t& v, std::uint64_t min, std::uint64_t max, std::string_view doc) \
      override;                                                                                               \
  void value(std::string_view key, float& v, float min, float max, std::string_view doc) override;           \
  void value(std::string_view key, double& v, double min, double max, std::string_view doc) override;        \
  void choice(std::string_view key, std::string& v, const std::vector<std::string>& choices,                 \
              std::string_view doc) override;                                                                 \
  void section(std::string_view key, std::string_view doc, const std::function<void(ConfigVisitor&)>& body)  \
      override;                                                                                               \
  [[noreturn]] void fail(std::string_view key, const std::string& message) const override;

/// A range gate given as two keys, `min_range_m` and `max_range_m`: each within its own bounds,
/// and the pair must leave something between them (a gate that keeps nothing is refused,
/// naming the second key).
void range_gate(ConfigVisitor& v, float& min_range_m, float min_low, float min_high, std::string_view min_doc,
                float& max_range_m, float max_low, float max_high, std::string_view max_doc);

/// An enum bound as a choice of names: `names` lists every (name, value) pair.
template <typename E>
struct EnumName {
  const char* name;
  E value;
};

template <typename E, std::size_t N>
void enum_choice(ConfigVisitor& v, std::string_view key, E& value, const EnumName<E> (&names)[N], std::string_view doc) {
  std::string text;
  std::vector<std::string> choices;
  for (const auto& entry : names) {
    choices.emplace_back(entry.name);
    if (entry.value == value) text = entry.name;
  }
  v.choice(key, text, choices, doc);
  for (const auto& entry : names) {
    if (text == entry.name) value = entry.value;
  }
}

}  // namespace saloam::settings
