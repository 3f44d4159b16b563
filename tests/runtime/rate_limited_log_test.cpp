#include "runtime/rate_limited_log.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace pbvs {
namespace {

constexpr int64_t kSecond = 1000000;  // us

TEST(RateLimitedLogTest, WritesAtMostOneLinePerKeyPerIntervalAndCountsTheRest) {
  std::vector<std::string> lines;
  RateLimitedLog log([&](const std::string& line) { lines.push_back(line); }, kSecond);
  EXPECT_TRUE(log.Log("nan", "bad", 0));
  for (int k = 1; k <= 9; ++k) EXPECT_FALSE(log.Log("nan", "bad", k * 100000));
  EXPECT_TRUE(log.Log("other", "different reason", 500000));  // keys are independent
  EXPECT_TRUE(log.Log("nan", "bad", kSecond));
  EXPECT_TRUE(log.Log("nan", "bad", 3 * kSecond));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "bad");
  EXPECT_EQ(lines[1], "different reason");
  EXPECT_EQ(lines[2], "bad (9 more since the last report)");
  EXPECT_EQ(lines[3], "bad");
}

TEST(RateLimitedLogTest, AClockStepBackwardsDoesNotSilenceAKey) {
  std::vector<std::string> lines;
  RateLimitedLog log([&](const std::string& line) { lines.push_back(line); }, kSecond);
  EXPECT_TRUE(log.Log("k", "a", 10 * kSecond));
  EXPECT_TRUE(log.Log("k", "b", 5 * kSecond));
  EXPECT_EQ(lines.size(), 2u);
}

TEST(RateLimitedLogTest, AnEmptySinkWritesNothing) {
  RateLimitedLog log(RateLimitedLog::Sink(), kSecond);
  EXPECT_TRUE(log.Log("k", "a", 0));
  EXPECT_FALSE(log.Log("k", "a", 1));
}

}  // namespace
}  // namespace pbvs
