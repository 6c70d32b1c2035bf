#include "daemon/settings/yaml_visitors.hpp"

#include <fmt/format.h>

namespace saloam::settings {
namespace {

// Shortest text that reads back to the same value (fmt's default for floating point).
template <typename T>
std::string number_text(T v) {
  return fmt::format("{}", v);
}

template <typename T>
std::string range_text(T min, T max) {
  return fmt::format("Range: {} to {}.", min, max);
}

std::string choices_text(const std::vector<std::string>& choices) {
  return fmt::format("One of: {}.", fmt::join(choices, ", "));
}

// Wraps a comment at about 96 columns.
std::string comment_lines(const std::string& indent, const std::string& text) {
  std::string out;
  std::string line;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find(' ', start);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(start, end - start);
    if (!line.empty() && indent.size() + 2 + line.size() + 1 + word.size() > 96) {
      out += indent + "# " + line + "\n";
      line.clear();
    }
    if (!line.empty()) line += ' ';
    line += word;
    start = end + 1;
  }
  if (!line.empty()) out += indent + "# " + line + "\n";
  return out;
}

}  // namespace

std::string quote_yaml(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// ---- YamlLoadVisitor

void YamlLoadVisitor::value(std::string_view key, bool& v, std::string_view) { reader_->read(std::string(key), v); }
void YamlLoadVisitor::value(std::string_view key, std::string& v, std::string_view) {
  reader_->read(std::string(key), v);
}
void YamlLoadVisitor::value(std::string_view key, int& v, int min, int max, std::string_view) {
  reader_->read(std::string(key), v, min, max);
}
void YamlLoadVisitor::value(std::string_view key, std::uint16_t& v, std::uint16_t min, std::uint16_t max,
                            std::string_view) {
  reader_->read(std::string(key), v, min, max);
}
void YamlLoadVisitor::value(std::string_view key, std::uint32_t& v, std::uint32_t min, std::uint32_t max,
                            std::string_view) {
  reader_->read(std::string(key), v, min, max);
}
void YamlLoadVisitor::value(std::string_view key, std::uint64_t& v, std::uint64_t min, std::uint64_t max,
                            std::string_view) {
  reader_->read(std::string(key), v, min, max);
}
void YamlLoadVisitor::value(std::string_view key, float& v, float min, float max, std::string_view) {
  reader_->read(std::string(key), v, min, max);
}
void YamlLoadVisitor::value(std::string_view key, double& v, double min, double max, std::string_view) {
  reader_->read(std::string(key), v, min, max);
}
void YamlLoadVisitor::choice(std::string_view key, std::string& v, const std::vector<std::string>& choices,
                             std::string_view) {
  reader_->read_choice(std::string(key), v, choices);
}
void YamlLoadVisitor::section(std::string_view key, std::string_view,
                              const std::function<void(ConfigVisitor&)>& body) {
  reader_->section(std::string(key), [&](config::YamlReader& child) {
    YamlLoadVisitor visitor(child);
    body(visitor);
  });
}
void YamlLoadVisitor::fail(std::string_view key, const std::string& message) const {
  reader_->fail(std::string(key), message);
}

// ---- FlatPrintVisitor

void FlatPrintVisitor::add(std::string_view key, std::string text) {
  entries_.emplace_back(prefix_ + std::string(key), std::move(text));
}
void FlatPrintVisitor::value(std::string_view key, bool& v, std::string_view) { add(key, v ? "true" : "false"); }
void FlatPrintVisitor::value(std::string_view key, std::string& v, std::string_view) { add(key, quote_yaml(v)); }
void FlatPrintVisitor::value(std::string_view key, int& v, int, int, std::string_view) { add(key, number_text(v)); }
void FlatPrintVisitor::value(std::string_view key, std::uint16_t& v, std::uint16_t, std::uint16_t, std::string_view) {
  add(key, number_text(v));
}
void FlatPrintVisitor::value(std::string_view key, std::uint32_t& v, std::uint32_t, std::uint32_t, std::string_view) {
  add(key, number_text(v));
}
void FlatPrintVisitor::value(std::string_view key, std::uint64_t& v, std::uint64_t, std::uint64_t, std::string_view) {
  add(key, number_text(v));
}
void FlatPrintVisitor::value(std::string_view key, float& v, float, float, std::string_view) {
  add(key, number_text(v));
}
void FlatPrintVisitor::value(std::string_view key, double& v, double, double, std::string_view) {
  add(key, number_text(v));
}
void FlatPrintVisitor::choice(std::string_view key, std::string& v, const std::vector<std::string>&,
                              std::string_view) {
  add(key, v);
}
void FlatPrintVisitor::section(std::string_view key, std::string_view,
                               const std::function<void(ConfigVisitor&)>& body) {
  const std::string saved = prefix_;
  prefix_ += std::string(key) + ".";
  body(*this);
  prefix_ = saved;
}
void FlatPrintVisitor::fail(std::string_view key, const std::string& message) const {
  throw config::ConfigError(prefix_ + std::string(key) + ": " + message);
}

// ---- DocumentedYamlVisitor

void DocumentedYamlVisitor::entry(std::string_view key, std::string_view doc, const std::string& detail,
                                  const std::string& value) {
  std::string comment(doc);
  if (!comment.empty() && comment.back() != '.') comment += '.';
  if (!detail.empty()) comment += " " + detail;
  comment += " Default: " + value + ".";
  text_ += comment_lines(indent_, comment);
  text_ += indent_ + std::string(key) + ": " + value + "\n";
}
void DocumentedYamlVisitor::value(std::string_view key, bool& v, std::string_view doc) {
  entry(key, doc, "", v ? "true" : "false");
}
void DocumentedYamlVisitor::value(std::string_view key, std::string& v, std::string_view doc) {
  entry(key, doc, "", quote_yaml(v));
}
void DocumentedYamlVisitor::value(std::string_view key, int& v, int min, int max, std::string_view doc) {
  entry(key, doc, range_text(min, max), number_text(v));
}
void DocumentedYamlVisitor::value(std::string_view key, std::uint16_t& v, std::uint16_t min, std::uint16_t max,
                                  std::string_view doc) {
  entry(key, doc, range_text(min, max), number_text(v));
}
void DocumentedYamlVisitor::value(std::string_view key, std::uint32_t& v, std::uint32_t min, std::uint32_t max,
                                  std::string_view doc) {
  entry(key, doc, range_text(min, max), number_text(v));
}
void DocumentedYamlVisitor::value(std::string_view key, std::uint64_t& v, std::uint64_t min, std::uint64_t max,
                                  std::string_view doc) {
  entry(key, doc, range_text(min, max), number_text(v));
}
void DocumentedYamlVisitor::value(std::string_view key, float& v, float min, float max, std::string_view doc) {
  entry(key, doc, range_text(min, max), number_text(v));
}
void DocumentedYamlVisitor::value(std::string_view key, double& v, double min, double max, std::string_view doc) {
  entry(key, doc, range_text(min, max), number_text(v));
}
void DocumentedYamlVisitor::choice(std::string_view key, std::string& v, const std::vector<std::string>& choices,
                                   std::string_view doc) {
  entry(key, doc, choices_text(choices), v);
}
void DocumentedYamlVisitor::section(std::string_view key, std::string_view doc,
                                    const std::function<void(ConfigVisitor&)>& body) {
  text_ += '\n';
  text_ += comment_lines(indent_, std::string(doc));
  text_ += indent_ + std::string(key) + ":\n";
  const std::string saved = indent_;
  indent_ += "  ";
  body(*this);
  indent_ = saved;
}
void DocumentedYamlVisitor::fail(std::string_view key, const std::string& message) const {
  throw config::ConfigError(std::string(key) + ": " + message);
}

}  // namespace saloam::settings
