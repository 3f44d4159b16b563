#include "camera_driver/exposure_clock.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include "test_support/test_checks.h"

namespace pbvs {
namespace {

constexpr int64_t kBusNow = 1797876137946258;  // us, the wall clock at receipt
constexpr int64_t kMonotonicNow = 5000000000;  // us, CLOCK_MONOTONIC read right after

TEST(ExposureClockTest, AMonotonicStampIsCarriedToTheBusClockAndBackToTheExposure) {
  ExposureClockOptions options;
  options.exposure_to_stamp_s = 0.012;
  ExposureClock clock(options);
  // Stamped 8 ms before receipt on the monotonic clock.
  const ExposureStamp stamp =
      clock.Convert(StampClock::kMonotonic, kMonotonicNow - 8000, kBusNow, kMonotonicNow);
  EXPECT_TRUE(stamp.from_driver);
  EXPECT_EQ(stamp.utime, kBusNow - 8000 - 12000);
}

TEST(ExposureClockTest, ABusClockStampIsTakenAsItIsAndNoStampMeansTheReceipt) {
  ExposureClock clock(ExposureClockOptions{});
  EXPECT_EQ(clock.Convert(StampClock::kBus, kBusNow - 3000, kBusNow, kMonotonicNow).utime,
            kBusNow - 3000);
  const ExposureStamp receipt = clock.Convert(StampClock::kNone, 0, kBusNow, kMonotonicNow);
  EXPECT_FALSE(receipt.from_driver);
  EXPECT_EQ(receipt.utime, kBusNow);
}

TEST(ExposureClockTest, AStampOnAnotherClockIsNotTrustedAndCounted) {
  ExposureClock clock(ExposureClockOptions{});
  // A "monotonic" stamp 10 s away from now: a driver on another clock.
  const ExposureStamp stamp =
      clock.Convert(StampClock::kMonotonic, kMonotonicNow - 10000000, kBusNow, kMonotonicNow);
  EXPECT_FALSE(stamp.from_driver);
  EXPECT_EQ(stamp.utime, kBusNow);
  EXPECT_EQ(clock.implausible_stamps(), 1);
}

TEST(ExposureClockTest, InvalidOptionsThrow) {
  ExposureClockOptions options;
  options.exposure_to_stamp_s = -0.001;
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { ExposureClock{options}; }, {"exposure_to_stamp_s: expected", "received -0.001"});
  options = ExposureClockOptions{};
  options.max_stamp_error_s = 0.0;
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { ExposureClock{options}; }, {"max_stamp_error_s: expected", "received 0"});
}

}  // namespace
}  // namespace pbvs
