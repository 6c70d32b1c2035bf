#include "drivers/can/dbc.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "drivers/can/bit_field.hpp"

namespace saloam::can {
namespace {

constexpr std::uint32_t kExtendedIdFlag = 0x80000000u;  // DBC marks extended ids with bit 31
constexpr unsigned long kMaxStandardId = 0x7FF;

// Bytes the E2E header of a profile occupies at offset 0 (CRC, then the counter).
std::optional<unsigned> e2e_header_bytes(const std::string& profile) {
  if (profile == "P01") return 2;  // CRC-8, counter in byte 1
  if (profile == "P05") return 3;  // CRC-16, counter in byte 2
  return std::nullopt;
}

}  // namespace

std::uint64_t DbcSignal::raw(std::span<const std::uint8_t> data) const { return get_bits(data, start_bit, length); }

double DbcSignal::physical(std::span<const std::uint8_t> data) const {
  const std::uint64_t value = raw(data);
  const double numeric = is_signed ? static_cast<double>(sign_extend(value, length)) : static_cast<double>(value);
  return numeric * factor + offset;
}

const DbcSignal* DbcMessage::signal(std::string_view wanted) const {
  for (const auto& s : signals)
    if (s.name == wanted) return &s;
  return nullptr;
}

const DbcMessage* Dbc::message(std::uint32_t id) const {
  for (const auto& m : messages)
    if (m.id == id) return &m;
  return nullptr;
}

Dbc parse_dbc(std::string_view text, const std::string& source) {
  Dbc dbc;
  std::istringstream in{std::string(text)};
  std::string line;
  int line_number = 0;
  DbcMessage* current = nullptr;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(fmt::format("{}:{}: {}", source, line_number, what));
  };
  while (std::getline(in, line)) {
    ++line_number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) {
      current = nullptr;
      continue;
    }
    std::string trimmed = line.substr(first);
    while (!trimmed.empty() && (trimmed.back() == '\r' || trimmed.back() == ' ')) trimmed.pop_back();
    if (trimmed.starts_with("BO_ ")) {
      // BO_ <id> <name>: <size> <transmitter>
      unsigned long id = 0;
      unsigned size = 0;
      char name[129] = {};
      if (std::sscanf(trimmed.c_str(), "BO_ %lu %128[A-Za-z0-9_] : %u", &id, name, &size) != 3)
        fail("malformed BO_ line");
      DbcMessage message;
      message.id = static_cast<std::uint32_t>(id);
      if (id & kExtendedIdFlag) fail("extended identifiers are not supported");
      if (id > kMaxStandardId) fail(fmt::format("message id {} is not a standard 11-bit identifier (<= 2047)", id));
      message.name = name;
      message.size = size;
      if (size == 0 || size > 64) fail(fmt::format("message {}: size {} not in 1..64", message.name, size));
      if (dbc.message(message.id)) fail(fmt::format("message id {} defined twice", id));
      dbc.messages.push_back(std::move(message));
      current = &dbc.messages.back();
    } else if (trimmed.starts_with("SG_ ")) {
      // SG_ <name> [<mux>] : <start>|<length>@<order><sign> (<factor>,<offset>) [<min>|<max>] "<unit>" <rx>
      if (!current) fail("SG_ outside a BO_ block");
      const auto colon = trimmed.find(':');
      char name[129] = {};
      if (colon == std::string::npos || std::sscanf(trimmed.c_str(), "SG_ %128[A-Za-z0-9_]", name) != 1)
        fail("malformed SG_ line");
      DbcSignal signal;
      signal.name = name;
      unsigned start = 0, length = 0;
      char order = 0, sign = 0;
      double factor = 0, offset = 0;
      int consumed = 0;
      if (std::sscanf(trimmed.c_str() + colon + 1, " %u|%u@%c%c (%lf,%lf) [%*[^]]]%n", &start, &length, &order, &sign,
                      &factor, &offset, &consumed) != 6 || consumed == 0)
        fail(fmt::format("signal {}: malformed bit position, scaling or range", signal.name));
      if (order == '0') fail(fmt::format("signal {}: Motorola byte order is not supported", signal.name));
      if (order != '1' || (sign != '+' && sign != '-')) fail(fmt::format("signal {}: bad '@{}{}'", signal.name, order, sign));
      const std::string rest = trimmed.substr(colon + 1 + static_cast<std::size_t>(consumed));
      const auto quote = rest.find('"');
      const auto end_quote = quote == std::string::npos ? std::string::npos : rest.find('"', quote + 1);
      if (end_quote == std::string::npos) fail(fmt::format("signal {}: no quoted unit", signal.name));
      signal.unit = rest.substr(quote + 1, end_quote - quote - 1);
      signal.start_bit = start;
      signal.length = length;
      signal.is_signed = sign == '-';
      signal.factor = factor;
      signal.offset = offset;
      // As a difference: start + length wraps for a start bit near 2^32.
      const unsigned message_bits = current->size * 8;
      if (length == 0 || length > 64 || start >= message_bits || length > message_bits - start)
        fail(fmt::format("signal {}: bits {}..{} outside the {}-byte message", signal.name, start,
                         std::uint64_t{start} + length - 1, current->size));
      current->signals.push_back(std::move(signal));
    } else if (trimmed.starts_with("BA_ ")) {
      // BA_ "<attribute>" BO_ <id> <value>;  (network and signal attributes are ignored)
      char name[129] = {};
      unsigned long id = 0;
      char value_text[257] = {};
      if (std::sscanf(trimmed.c_str(), "BA_ \"%128[^\"]\" BO_ %lu %256[^;]", name, &id, value_text) != 3) continue;
      DbcMessage* message = nullptr;
      for (auto& m : dbc.messages)
        if (m.id == id) message = &m;
      if (!message) fail(fmt::format("attribute for unknown message id {}", id));
      std::string value = value_text;
      while (!value.empty() && value.back() == ' ') value.pop_back();
      if (value.size() >= 2 && value.front() == '"') value = value.substr(1, value.size() - 2);
      const std::string attribute = name;
      char* end = nullptr;
      const long number = std::strtol(value.c_str(), &end, 10);
      const bool is_number = !value.empty() && *end == '\0';
      if (attribute == "VFrameFormat") {
        message->fd = is_number && (number == 14 || number == 15);
      } else if (attribute == "E2E_Profile") {
        if (!value.empty()) {
          const auto header = e2e_header_bytes(value);
          if (!header) fail(fmt::format("message {}: E2E_Profile '{}' is not P01 or P05", message->name, value));
          if (message->size < *header) {
            fail(fmt::format("message {}: {} bytes cannot hold the {}-byte {} header", message->name, message->size,
                             *header, value));
          }
        }
        message->e2e_profile = value;
      } else if (attribute == "E2E_DataID") {
        if (!is_number || number < 0 || number > 0xFFFF) fail(fmt::format("E2E_DataID '{}' not in 0..65535", value));
        message->e2e_data_id = static_cast<std::uint16_t>(number);
      }
    } else {
      current = nullptr;
    }
  }
  if (dbc.messages.empty()) fail("no BO_ message");
  return dbc;
}

Dbc load_dbc(const std::filesystem::path& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error(fmt::format("{}: cannot open", path.string()));
  std::ostringstream text;
  text << file.rdbuf();
  return parse_dbc(text.str(), path.string());
}

}  // namespace saloam::can
