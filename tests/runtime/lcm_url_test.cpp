#include "runtime/lcm_url.h"

#include <string>

#include <gtest/gtest.h>

namespace pbvs {
namespace {

TEST(LcmUrlTest, AddsTheReceiveBufferToUdpmUrlsThatLackIt) {
  EXPECT_EQ(WithReceiveBufferSize(""),
            "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608");
  EXPECT_EQ(WithReceiveBufferSize("udpm://239.255.76.67:7667"),
            "udpm://239.255.76.67:7667?recv_buf_size=8388608");
  EXPECT_EQ(WithReceiveBufferSize("udpm://239.255.76.67:7667?", 1000),
            "udpm://239.255.76.67:7667?recv_buf_size=1000");
  EXPECT_EQ(WithReceiveBufferSize("udpm://239.255.76.67:7667?ttl=0&recv_buf_size=1000"),
            "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=1000");
  EXPECT_EQ(WithReceiveBufferSize("file:///tmp/log?mode=r"), "file:///tmp/log?mode=r");
  EXPECT_EQ(WithReceiveBufferSize("memq://"), "memq://");
}

TEST(LcmUrlTest, TheProjectsUrlIsLcmsDefaultWithTheImageBuffer) {
  EXPECT_EQ(std::string(kProjectLcmUrl), WithReceiveBufferSize(kLcmDefaultUrl));
}

TEST(LcmUrlTest, WarnsNamingTheSysctlOnlyWhenTheKernelCapsTheBuffer) {
  const std::string warning = ReceiveBufferWarning(kProjectLcmUrl, 212992);
  EXPECT_NE(warning.find("8388608"), std::string::npos) << warning;
  EXPECT_NE(warning.find("212992"), std::string::npos) << warning;
  EXPECT_NE(warning.find("sudo sysctl -w net.core.rmem_max=8388608"), std::string::npos)
      << warning;
  EXPECT_EQ(ReceiveBufferWarning(kProjectLcmUrl, 8388608), "");
  EXPECT_EQ(ReceiveBufferWarning(kProjectLcmUrl, 0), "");  // unknown: no guess
  EXPECT_EQ(ReceiveBufferWarning(kLcmDefaultUrl, 212992), "");  // asks for none
  EXPECT_EQ(ReceiveBufferWarning("memq://", 212992), "");
  EXPECT_EQ(ReceiveBufferWarning("udpm://not-a-group", 212992), "");
}

}  // namespace
}  // namespace pbvs
