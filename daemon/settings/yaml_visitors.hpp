#pragma once
// The visitors of config_visitor.hpp: a YAML reader (through config::YamlReader, which names
// file, key path and line in every error), a printer of the documented YAML file and a
// printer of flat `key.path: value` lines (the effective config in the log).

#include <string>
#include <utility>
#include <vector>

#include "daemon/config/yaml_reader.hpp"
#include "daemon/settings/config_visitor.hpp"

namespace saloam::settings {

/// Reads every visited key from a YamlReader (absent keys keep their value).
class YamlLoadVisitor final : public ConfigVisitor {
 public:
  explicit YamlLoadVisitor(config::YamlReader& reader) : reader_(&reader) {}
  bool loading() const override { return true; }
  SALOAM_CONFIG_VISITOR_OVERRIDES

 private:
  config::YamlReader* reader_;
};

/// Collects `key.path` -> printed value, in visiting order.
class FlatPrintVisitor final : public ConfigVisitor {
 public:
  using Entries = std::vector<std::pair<std::string, std::string>>;
  bool loading() const override { return false; }
  SALOAM_CONFIG_VISITOR_OVERRIDES

  const Entries& entries() const { return entries_; }

 private:
  void add(std::string_view key, std::string text);
  std::string prefix_;
  Entries entries_;
};

/// Writes the documented YAML file: every key with a comment (doc, range or choices, and
/// "Default: <value>"), sections with theirs. Meant for the built-in defaults.
class DocumentedYamlVisitor final : public ConfigVisitor {
 public:
  bool loading() const override { return false; }
  SALOAM_CONFIG_VISITOR_OVERRIDES

  const std::string& text() const { return text_; }

 private:
  void entry(std::string_view key, std::string_view doc, const std::string& detail, const std::string& value);
  std::string indent_;
  std::string text_;
};

/// YAML spelling of a string value: double-quoted, with backslash and quote escaped.
std::string quote_yaml(std::string_view text);

}  // namespace saloam::settings
