#pragma once
// Reads a YAML config into plain config structs, refusing what it does not understand.
//
// Every key read is marked; `finish()` then refuses any key left unread, so a misspelt key is
// an error at start-up rather than a silently ignored setting. A key given twice in one mapping
// is refused too. Errors name the file, the line and the full key path
// ("odometry.huber_m: expected a number > 0, got -1 (line 12)").

#include <functional>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace saloam::config {

/// A config error; the message names file, line and key.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One mapping of the config; child mappings share the file name and report their own path.
class YamlReader {
 public:
  /// Parses `path`; throws ConfigError naming the file and line on a syntax error.
  static YamlReader from_file(const std::string& path);
  /// Parses `text` (tests); `source` names it in messages.
  static YamlReader from_string(const std::string& text, const std::string& source = "<string>");

  /// Reads `key` into `value` if present (the default stays otherwise). T: bool, integers,
  /// double, float, std::string, std::vector<double>/<std::string> (no 8-bit integers: YAML reads them as characters).
  template <typename T>
  void read(const std::string& key, T& value);

  /// Reads a number and checks min <= value <= max.
  template <typename T>
  void read(const std::string& key, T& value, T min, T max);

  /// Reads a string that must be one of `choices`.
  void read_choice(const std::string& key, std::string& value, const std::vector<std::string>& choices);

  /// Calls `body` with the child mapping at `key` if present; the child is finished after.
  void section(const std::string& key, const std::function<void(YamlReader&)>& body);

  /// True if the mapping has `key` (does not mark it read).
  bool has(const std::string& key) const;

  /// Throws ConfigError for the first key that was never read.
  void finish() const;

  /// Error helper for checks across several keys.
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

 private:
  /// Throws ConfigError for a key the mapping gives twice.
  YamlReader(YAML::Node node, std::string file, std::string path);
  void refuse_repeated_keys() const;
  std::optional<YAML::Node> take(const std::string& key);
  std::string where(const std::string& key, const YAML::Node& node) const;
  template <typename T>
  T convert(const std::string& key, const YAML::Node& node) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;  ///< "" at the top, "odometry." inside a section
  std::set<std::string> read_;
};

}  // namespace saloam::config
