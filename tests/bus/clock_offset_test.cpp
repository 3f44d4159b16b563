#include "bus/clock_offset.h"

#include <gtest/gtest.h>

#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;

constexpr int64_t kT0 = 1700000000000000;  // us
constexpr int64_t kS = 1000000;

TEST(ClockOffsetMonitorTest, TheSmallestDelayGivesTheOffsetAndABeyondOneIsWarnedOnce) {
  ClockOffsetMonitor monitor;
  // A tracker on another host whose clock is 20 ms ahead: delays of 0.3 .. 2.3 ms.
  for (int k = 0; k < 10; ++k) {
    const int64_t sent = kT0 + k * kS;  // its clock
    monitor.Add("pbvs_tracker pid 7", sent, sent - 20000 + 300 + 200 * (k % 11));
    monitor.Add("pbvs_estimator pid 9", kT0 + k * kS, kT0 + k * kS + 150);  // this host
  }
  const std::vector<ClockOffset> offsets = monitor.Offsets();
  ASSERT_EQ(offsets.size(), 2u);
  EXPECT_EQ(offsets[1].source, "pbvs_tracker pid 7");
  EXPECT_NEAR(offsets[1].offset_s, 0.0197, 1e-9);  // the offset less the smallest delay
  EXPECT_NEAR(offsets[0].offset_s, -0.00015, 1e-9);
  const std::vector<std::string> warnings = monitor.TakeWarnings();
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_TRUE(Contains(warnings[0], "the clock of 'pbvs_tracker pid 7' is 19.7 ms ahead of"));
  EXPECT_TRUE(Contains(warnings[0], "chrony or PTP"));
  EXPECT_TRUE(monitor.TakeWarnings().empty());  // once
}

TEST(ClockOffsetMonitorTest, NothingIsWarnedBeforeAFullWindowOrWithinTheLimit) {
  ClockOffsetMonitor monitor({0.002, 5});
  for (int k = 0; k < 4; ++k) monitor.Add("far", kT0 + k * kS, kT0 + k * kS - 50000);
  EXPECT_TRUE(monitor.TakeWarnings().empty());  // 4 of 5
  monitor.Add("far", kT0 + 4 * kS, kT0 + 4 * kS - 50000);
  EXPECT_TRUE(Contains(monitor.TakeWarnings().at(0), "50.0 ms ahead of"));
  for (int k = 0; k < 5; ++k) monitor.Add("near", kT0 + k * kS, kT0 + k * kS + 1500);
  EXPECT_TRUE(monitor.TakeWarnings().empty());  // 1.5 ms: within 2 ms
  EXPECT_TRUE(Contains(test::ErrorOf<std::invalid_argument>([] { ClockOffsetMonitor m({0.0, 5}); }),
                       "warn_offset_s: expected a time > 0 s"));
}

}  // namespace
}  // namespace pbvs
