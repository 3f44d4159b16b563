#include "estimation/core/model_update_schedule.h"

#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_support/test_checks.h"

namespace pbvs {
namespace {

std::vector<int> UpdateFrames(ModelUpdatePairs pairs, int interval, int frames) {
  std::vector<int> updates;
  for (int k = 0; k < frames; ++k) {
    if (IsModelUpdateFrame(pairs, interval, k)) updates.push_back(k);
  }
  return updates;
}

TEST(ModelUpdateScheduleTest, PaperUpdatesEveryNFrames) {
  EXPECT_EQ(UpdateFrames(ModelUpdatePairs::kPaper, 3, 13), (std::vector<int>{3, 6, 9, 12}));
}

TEST(ModelUpdateScheduleTest, EveryFrameUpdatesFromFrameN) {
  EXPECT_EQ(UpdateFrames(ModelUpdatePairs::kEveryFrame, 3, 8), (std::vector<int>{3, 4, 5, 6, 7}));
}

TEST(ModelUpdateScheduleTest, DisjointUpdatesInTheOddBlocks) {
  // Frames 0..2 pair with 3..5, 6..8 with 9..11.
  EXPECT_EQ(UpdateFrames(ModelUpdatePairs::kDisjoint, 3, 14),
            (std::vector<int>{3, 4, 5, 9, 10, 11}));
}

TEST(ModelUpdateScheduleTest, DisjointUsesEveryViewInExactlyOnePair) {
  const int interval = 60, frames = 1800;
  std::multiset<int> views;
  for (const int k : UpdateFrames(ModelUpdatePairs::kDisjoint, interval, frames)) {
    views.insert(k - interval);
    views.insert(k);
  }
  for (int k = 0; k < frames; ++k) EXPECT_EQ(views.count(k), 1u) << "view " << k;
}

TEST(ModelUpdateScheduleTest, EveryFrameUsesInnerViewsTwice) {
  const int interval = 4, frames = 20;
  std::multiset<int> views;
  for (const int k : UpdateFrames(ModelUpdatePairs::kEveryFrame, interval, frames)) {
    views.insert(k - interval);
    views.insert(k);
  }
  for (int k = 0; k < frames; ++k) {
    const bool inner = k >= interval && k < frames - interval;
    EXPECT_EQ(views.count(k), inner ? 2u : 1u) << "view " << k;
  }
}

TEST(ModelUpdateScheduleTest, IntervalOneAndNames) {
  EXPECT_EQ(UpdateFrames(ModelUpdatePairs::kPaper, 1, 4), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(UpdateFrames(ModelUpdatePairs::kDisjoint, 1, 6), (std::vector<int>{1, 3, 5}));
  EXPECT_EQ(ModelUpdatePairsName(ModelUpdatePairs::kPaper), "paper");
  EXPECT_EQ(ModelUpdatePairsName(ModelUpdatePairs::kEveryFrame), "every_frame");
  EXPECT_EQ(ModelUpdatePairsName(ModelUpdatePairs::kDisjoint), "disjoint");
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [] { IsModelUpdateFrame(ModelUpdatePairs::kPaper, 0, 5); },
      {"expected an interval >= 1 frame", "received 0"});
}

}  // namespace
}  // namespace pbvs
