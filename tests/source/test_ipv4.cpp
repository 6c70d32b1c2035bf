// IPv4 addresses and endpoints as the tools and the config spell them: dotted quads only, host
// names through the resolver, and no legacy numeric forms taken for an address.

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "drivers/source/ipv4.hpp"

namespace saloam::source {
namespace {

std::string error_of(const std::string& host) {
  try {
    (void)resolve_ipv4(host);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(Ipv4, DottedQuadsOnly) {
  EXPECT_EQ(parse_ipv4("192.168.1.201"), 0xC0A801C9U);
  EXPECT_EQ(parse_ipv4("0.0.0.0"), 0U);
  EXPECT_EQ(parse_ipv4("255.255.255.255"), 0xFFFFFFFFU);
  for (const char* bad : {"1.2.3", "1.2.3.4.5", "256.1.1.1", "1.2.3.-4", "1.2.3.4 ", "", "10", "1..2.3", "0001.2.3.4"}) {
    EXPECT_FALSE(parse_ipv4(bad).has_value()) << bad;
  }
  EXPECT_EQ(format_ipv4(0xC0A801C9U), "192.168.1.201");
}

TEST(Ipv4, AMistypedAddressIsNotResolvedAsALegacyForm) {
  // getaddrinfo would take "1.2.3" for 1.2.0.3 and "10" for 0.0.0.10.
  for (const char* typo : {"1.2.3", "10", "1.2.3.4.5", "192.168.1.2011"}) {
    EXPECT_NE(error_of(typo).find(std::string("'") + typo + "' is not an IPv4 address"), std::string::npos)
        << typo << ": " << error_of(typo);
  }
  EXPECT_EQ(resolve_ipv4("192.168.1.201"), 0xC0A801C9U);
  EXPECT_EQ(resolve_ipv4("localhost"), 0x7F000001U);  // /etc/hosts: no network needed
}

TEST(Ipv4, EndpointsNeedAHostAndAPort) {
  EXPECT_EQ(resolve_endpoint("127.0.0.1:2368"), (UdpEndpoint{0x7F000001U, 2368}));
  for (const char* bad : {"127.0.0.1", "127.0.0.1:", ":2368", "127.0.0.1:0", "127.0.0.1:65536", "127.0.0.1:23x"}) {
    EXPECT_THROW((void)resolve_endpoint(bad), std::invalid_argument) << bad;
  }
  EXPECT_THROW((void)resolve_endpoint("1.2.3:2368"), std::invalid_argument);
}

}  // namespace
}  // namespace saloam::source
