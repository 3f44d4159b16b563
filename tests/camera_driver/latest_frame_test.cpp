#include "camera_driver/latest_frame.h"

#include <thread>

#include <gtest/gtest.h>

namespace pbvs {
namespace {

CapturedAt FrameAt(int64_t utime) {
  CapturedAt at;
  at.frame.width = 1;
  at.frame.height = 1;
  at.frame.pixels = {static_cast<uint8_t>(utime & 0xff)};
  at.bus_utime = utime;
  return at;
}

// A live camera: the publisher gets the newest frame only; the ones it never saw are counted.
TEST(LatestFrameTest, LiveOverwritesAndCountsWhatWasNeverPublished) {
  LatestFrame slot(/*overwrite=*/true);
  EXPECT_TRUE(slot.Put(FrameAt(1)));
  EXPECT_TRUE(slot.Put(FrameAt(2)));
  EXPECT_TRUE(slot.Put(FrameAt(3)));
  const std::optional<CapturedAt> taken = slot.Take(0);
  ASSERT_TRUE(taken.has_value());
  EXPECT_EQ(taken->bus_utime, 3);
  EXPECT_EQ(slot.overwritten(), 2);
  EXPECT_FALSE(slot.Take(1000).has_value());  // nothing new: a timeout, not closed
  EXPECT_FALSE(slot.closed());
}

// A recording: the capture side waits until the publisher has taken the frame, so every
// frame is published in order.
TEST(LatestFrameTest, ARecordingWaitsSoThatEveryFrameIsPublished) {
  LatestFrame slot(/*overwrite=*/false);
  std::thread producer([&] {
    for (int64_t k = 1; k <= 50; ++k) ASSERT_TRUE(slot.Put(FrameAt(k)));
    slot.Close("");
  });
  std::vector<int64_t> seen;
  while (true) {
    std::optional<CapturedAt> at = slot.Take(2000000);
    if (!at) break;
    seen.push_back(at->bus_utime);
  }
  producer.join();
  ASSERT_EQ(seen.size(), 50u);
  for (size_t k = 0; k < seen.size(); ++k) EXPECT_EQ(seen[k], static_cast<int64_t>(k + 1));
  EXPECT_EQ(slot.overwritten(), 0);
  EXPECT_TRUE(slot.closed());
  EXPECT_EQ(slot.close_reason(), "");
}

TEST(LatestFrameTest, CloseReleasesAWaitingProducerAndKeepsTheFirstReason) {
  LatestFrame slot(/*overwrite=*/false);
  ASSERT_TRUE(slot.Put(FrameAt(1)));
  std::thread producer([&] { EXPECT_FALSE(slot.Put(FrameAt(2))); });
  slot.Close("camera unplugged");
  producer.join();
  slot.Close("later");
  EXPECT_EQ(slot.close_reason(), "camera unplugged");
  // The frame already handed over is still delivered, then the slot reads as closed.
  EXPECT_TRUE(slot.Take(0).has_value());
  EXPECT_FALSE(slot.Take(0).has_value());
}

}  // namespace
}  // namespace pbvs
