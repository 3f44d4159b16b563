#include "runtime/lcm_url.h"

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

}  // namespace
}  // namespace pbvs
