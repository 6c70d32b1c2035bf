#include "daemon/config/yaml_reader.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <sstream>
#include <type_traits>
#include <utility>

namespace saloam::config {
namespace {

template <typename T>
std::string type_name() {
  if constexpr (std::is_same_v<T, bool>) return "true or false";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else if constexpr (std::is_floating_point_v<T>) return "a number";
  else if constexpr (std::is_same_v<T, std::string>) return "a string";
  else return "a list";
}

template <typename T>
std::string show(const T& value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

YamlReader::YamlReader(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
  refuse_repeated_keys();
}

// yaml-cpp keeps both entries of a key given twice, and a lookup finds one of them: an edit that
// adds a key already set further up would be ignored, or would override, without a word.
void YamlReader::refuse_repeated_keys() const {
  if (!node_.IsMap()) return;
  std::map<std::string, int> first_line;
  for (const auto& entry : node_) {
    if (!entry.first.IsScalar()) throw ConfigError(where("?", entry.first) + ": a key must be a plain name");
    const std::string key = entry.first.Scalar();
    const int line = entry.first.Mark().line + 1;
    const auto [it, inserted] = first_line.emplace(key, line);
    if (!inserted) {
      throw ConfigError(where(key, entry.first) + ": given twice (first at line " + std::to_string(it->second) + ")");
    }
  }
}

YamlReader YamlReader::from_file(const std::string& path) {
  try {
    YAML::Node root = YAML::LoadFile(path);
    if (!root.IsMap() && !root.IsNull()) {
      throw ConfigError(path + ": the config must be a YAML mapping of keys");
    }
    return YamlReader(root, path, "");
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open the config file");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

YamlReader YamlReader::from_string(const std::string& text, const std::string& source) {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsMap() && !root.IsNull()) throw ConfigError(source + ": the config must be a YAML mapping of keys");
    return YamlReader(root, source, "");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

std::string YamlReader::where(const std::string& key, const YAML::Node& node) const {
  std::string text = file_ + ": " + path_ + key;
  const YAML::Mark mark = node.Mark();
  if (!mark.is_null()) text += " (line " + std::to_string(mark.line + 1) + ")";
  return text;
}

void YamlReader::fail(const std::string& key, const std::string& message) const {
  const YAML::Node node = (node_.IsMap() && node_[key]) ? node_[key] : node_;
  throw ConfigError(where(key, node) + ": " + message);
}

bool YamlReader::has(const std::string& key) const { return node_.IsMap() && node_[key]; }

std::optional<YAML::Node> YamlReader::take(const std::string& key) {
  if (!has(key)) return std::nullopt;
  read_.insert(key);
  return node_[key];
}

template <typename T>
T YamlReader::convert(const std::string& key, const YAML::Node& node) const {
  const auto bad = [&]() -> ConfigError {
    std::string got = node.IsScalar() ? "'" + node.Scalar() + "'" : (node.IsSequence() ? "a list" : "a mapping");
    return ConfigError(where(key, node) + ": expected " + type_name<T>() + ", got " + got);
  };
  if constexpr (std::is_same_v<T, std::vector<double>> || std::is_same_v<T, std::vector<std::string>>) {
    if (!node.IsSequence()) throw bad();
    T out;
    for (const auto& item : node) {
      out.push_back(convert<typename T::value_type>(key, item));
    }
    return out;
  } else {
    if (!node.IsScalar()) throw bad();
    T out{};
    if (!YAML::convert<T>::decode(node, out)) throw bad();
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(out)) throw ConfigError(where(key, node) + ": must be a finite number");
    }
    return out;
  }
}

template <typename T>
void YamlReader::read(const std::string& key, T& value) {
  if (const auto node = take(key)) value = convert<T>(key, *node);
}

template <typename T>
void YamlReader::read(const std::string& key, T& value, T min, T max) {
  const auto node = take(key);
  if (!node) return;
  const auto outside = [&](const auto& given) {
    return ConfigError(where(key, *node) + ": " + show(given) + " is outside [" + show(min) + ", " + show(max) + "]");
  };
  // An integer too large for the key's type (a port of 70000) is out of range, not "not an
  // integer": read it wide first, so that the message gives the range. (A number beyond long
  // long, or not an integer, goes on to the type's own conversion and its message.)
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    long long wide = 0;
    if (node->IsScalar() && YAML::convert<long long>::decode(*node, wide)) {
      if (std::cmp_less(wide, min) || std::cmp_greater(wide, max)) throw outside(wide);
      value = static_cast<T>(wide);
      return;
    }
  }
  const T candidate = convert<T>(key, *node);
  if (candidate < min || candidate > max) throw outside(candidate);
  value = candidate;
}

void YamlReader::read_choice(const std::string& key, std::string& value, const std::vector<std::string>& choices) {
  const auto node = take(key);
  if (!node) return;
  const auto candidate = convert<std::string>(key, *node);
  for (const auto& choice : choices) {
    if (choice == candidate) {
      value = candidate;
      return;
    }
  }
  std::string list;
  for (const auto& choice : choices) list += (list.empty() ? "" : ", ") + choice;
  throw ConfigError(where(key, *node) + ": '" + candidate + "' is not one of: " + list);
}

void YamlReader::section(const std::string& key, const std::function<void(YamlReader&)>& body) {
  const auto node = take(key);
  if (!node || node->IsNull()) return;
  if (!node->IsMap()) throw ConfigError(where(key, *node) + ": expected a mapping of keys");
  YamlReader child(*node, file_, path_ + key + ".");
  body(child);
  child.finish();
}

void YamlReader::finish() const {
  if (!node_.IsMap()) return;
  for (const auto& entry : node_) {
    const auto key = entry.first.as<std::string>();
    if (!read_.contains(key)) {
      throw ConfigError(where(key, entry.first) + ": unknown key");
    }
  }
}

#define SALOAM_YAML_READ(T) template void YamlReader::read<T>(const std::string&, T&);
#define SALOAM_YAML_READ_NUMBER(T) \
  SALOAM_YAML_READ(T)              \
  template void YamlReader::read<T>(const std::string&, T&, T, T);
SALOAM_YAML_READ(bool)
SALOAM_YAML_READ(std::string)
SALOAM_YAML_READ(std::vector<double>)
SALOAM_YAML_READ(std::vector<std::string>)
SALOAM_YAML_READ_NUMBER(int)
SALOAM_YAML_READ_NUMBER(unsigned)
SALOAM_YAML_READ_NUMBER(std::int64_t)
SALOAM_YAML_READ_NUMBER(std::uint64_t)
SALOAM_YAML_READ_NUMBER(std::uint16_t)
SALOAM_YAML_READ_NUMBER(float)
SALOAM_YAML_READ_NUMBER(double)
#undef SALOAM_YAML_READ_NUMBER
#undef SALOAM_YAML_READ

}  // namespace saloam::config
