#include "drivers/source/ipv4.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <charconv>
#include <stdexcept>

#include <fmt/format.h>

namespace saloam::source {

std::optional<std::uint32_t> parse_ipv4(std::string_view text) {
  std::uint32_t address = 0;
  const char* p = text.data();
  const char* const end = text.data() + text.size();
  for (int octet = 0; octet < 4; ++octet) {
    if (octet > 0) {
      if (p == end || *p != '.') return std::nullopt;
      ++p;
    }
    unsigned value = 0;
    const auto [next, ec] = std::from_chars(p, end, value);
    // One to three digits each, no sign, no leading '+', value 0..255.
    if (ec != std::errc() || next == p || next - p > 3 || value > 255) return std::nullopt;
    address = (address << 8) | value;
    p = next;
  }
  if (p != end) return std::nullopt;
  return address;
}

std::string format_ipv4(std::uint32_t ipv4) {
  return fmt::format("{}.{}.{}.{}", ipv4 >> 24, (ipv4 >> 16) & 0xFF, (ipv4 >> 8) & 0xFF, ipv4 & 0xFF);
}

std::uint32_t resolve_ipv4(std::string_view host) {
  if (const auto literal = parse_ipv4(host)) return *literal;
  // Digits and dots only is no host name (no top-level domain is numeric): a mistyped address,
  // which getaddrinfo would take in inet_aton's old forms ("1.2.3" = 1.2.0.3, "10" = 0.0.0.10).
  if (!host.empty() && host.find_first_not_of("0123456789.") == std::string_view::npos) {
    throw std::invalid_argument(fmt::format("'{}' is not an IPv4 address (four numbers 0-255, such as 192.168.1.201)", host));
  }
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const std::string name(host);
  const int rc = ::getaddrinfo(name.c_str(), nullptr, &hints, &found);
  if (rc != 0 || found == nullptr) {
    throw std::invalid_argument(fmt::format("cannot resolve '{}' to an IPv4 address: {}", name, ::gai_strerror(rc)));
  }
  const auto* address = reinterpret_cast<const sockaddr_in*>(found->ai_addr);
  const std::uint32_t ipv4 = ntohl(address->sin_addr.s_addr);
  ::freeaddrinfo(found);
  return ipv4;
}

UdpEndpoint resolve_endpoint(std::string_view text) {
  const auto colon = text.rfind(':');
  if (colon == std::string_view::npos || colon == 0 || colon + 1 == text.size()) {
    throw std::invalid_argument(fmt::format("'{}' is not HOST:PORT", text));
  }
  const std::string_view port_text = text.substr(colon + 1);
  unsigned port = 0;
  const auto [next, ec] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (ec != std::errc() || next != port_text.data() + port_text.size() || port == 0 || port > 65535) {
    throw std::invalid_argument(fmt::format("'{}': port '{}' is not a number in 1..65535", text, port_text));
  }
  return {resolve_ipv4(text.substr(0, colon)), static_cast<std::uint16_t>(port)};
}

std::string format_endpoint(const UdpEndpoint& endpoint) {
  return fmt::format("{}:{}", format_ipv4(endpoint.ipv4), endpoint.port);
}

}  // namespace saloam::source
