#include "runtime/network_check.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;

// /proc/net/route as the kernel prints it: a default route by eth0, 10.77.0.0/24 by veth0,
// multicast by veth0 (addresses in network byte order, printed little-endian).
constexpr const char* kRoutes =
    "Iface\tDestination\tGateway \tFlags\tRefCnt\tUse\tMetric\tMask\t\tMTU\tWindow\tIRTT\n"
    "eth0\t00000000\t0100000A\t0003\t0\t0\t0\t00000000\t0\t0\t0\n"
    "veth0\t00004D0A\t00000000\t0001\t0\t0\t0\t00FFFFFF\t0\t0\t0\n"
    "veth0\t000000E0\t00000000\t0001\t0\t0\t0\t000000F0\t0\t0\t0\n";

TEST(NetworkCheckTest, ParsesTheUrlAndTheRouteTable) {
  const LcmUrlParts url = ParseLcmUrl("udpm://239.255.76.67:7667?ttl=1&recv_buf_size=8388608");
  EXPECT_EQ(url.group, "239.255.76.67");
  EXPECT_EQ(url.port, 7667);
  EXPECT_EQ(url.ttl, 1);
  EXPECT_EQ(url.recv_buf_size, 8388608);
  EXPECT_EQ(ParseLcmUrl("").ttl, 0);  // LCM's default
  const std::vector<Ipv4Route> routes = ParseProcNetRoute(kRoutes);
  ASSERT_EQ(routes.size(), 3u);
  EXPECT_EQ(routes[2].destination, 0xE0000000u);
  EXPECT_EQ(routes[2].mask, 0xF0000000u);
  // The /4 multicast route beats the default route; without it the default route serves.
  EXPECT_EQ(RouteInterface(routes, 0xEFFF4C43u), "veth0");
  EXPECT_EQ(RouteInterface({routes[0]}, 0xEFFF4C43u), "eth0");
  EXPECT_EQ(RouteInterface({}, 0xEFFF4C43u), "");
}

TEST(NetworkCheckTest, BadUrlsAreClearErrors) {
  for (const char* bad : {"udpm://notanip:7667", "udpm://10.0.0.1:7667", "tcpq://1.2.3.4:5",
                          "udpm://239.255.76.67:port"}) {
    EXPECT_TRUE(Contains(test::ErrorOf<std::invalid_argument>([&] { ParseLcmUrl(bad); }),
                         std::string("received '") + bad + "'"))
        << bad;
  }
}

TEST(NetworkCheckTest, EachProblemIsNamedWithItsFix) {
  NetworkFacts facts;
  facts.routes = ParseProcNetRoute(kRoutes);
  facts.rmem_max = 16777216;
  facts.rmem_default = 212992;
  NetworkNeeds needs{true, 307200, true};
  EXPECT_TRUE(NetworkWarnings(ParseLcmUrl("udpm://239.255.76.67:7667?ttl=1&recv_buf_size=8388608"),
                              facts, needs)
                  .empty());

  const auto ttl0 = NetworkWarnings(ParseLcmUrl("udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608"),
                                    facts, needs);
  ASSERT_EQ(ttl0.size(), 1u);
  EXPECT_TRUE(Contains(ttl0[0], "ttl=0 keeps every message on this host"));

  facts.rmem_max = 1000000;  // caps the 8 MB asked for below 4 images
  const auto small = NetworkWarnings(
      ParseLcmUrl("udpm://239.255.76.67:7667?ttl=1&recv_buf_size=8388608"), facts, needs);
  ASSERT_EQ(small.size(), 1u);
  EXPECT_TRUE(Contains(small[0], "capped by net.core.rmem_max 1000000"));
  EXPECT_TRUE(Contains(small[0], "sysctl -w net.core.rmem_max=8388608"));

  facts.routes.clear();
  const auto none = NetworkWarnings(ParseLcmUrl("udpm://239.255.76.67:7667?ttl=1"), facts,
                                    NetworkNeeds{false, 0, false});
  ASSERT_EQ(none.size(), 1u);
  EXPECT_TRUE(Contains(none[0], "no route for the multicast group 239.255.76.67"));

  facts.routes = {{"lo", 0xE0000000u, 0xF0000000u, true}};
  const auto lo = NetworkWarnings(ParseLcmUrl("udpm://239.255.76.67:7667?ttl=1"), facts,
                                  NetworkNeeds{false, 0, true});
  ASSERT_EQ(lo.size(), 1u);
  EXPECT_TRUE(Contains(lo[0], "leaves by lo"));
}

}  // namespace
}  // namespace pbvs
