#include "tracking/feature_tracker.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace pbvs {
namespace {

TEST(FeatureTrackerTest, PredictionFreshnessIsSymmetricInTime) {
  GrayImage image;
  image.utime = 10000000;
  FeatureFrame prediction;
  prediction.utime = image.utime - 50000;  // 50 ms older
  EXPECT_TRUE(IsPredictionFresh(prediction, image, 0.1));
  EXPECT_FALSE(IsPredictionFresh(prediction, image, 0.04));
  prediction.utime = image.utime + 200000;  // from the future: clocks disagree
  EXPECT_FALSE(IsPredictionFresh(prediction, image, 0.1));
  prediction.utime = image.utime;
  EXPECT_TRUE(IsPredictionFresh(prediction, image, 0.001));
}

TEST(FeatureTrackerTest, FindFeatureByLabel) {
  FeatureFrame frame;
  frame.features.resize(2);
  frame.features[0].label = 4;
  frame.features[1].label = 9;
  EXPECT_EQ(FindFeature(frame, 9), &frame.features[1]);
  EXPECT_EQ(FindFeature(frame, 5), nullptr);
}

TEST(FeatureTrackerTest, FeatureFrameCarriesTheImageTimeAndSeq) {
  GrayImage image;
  image.utime = 123456;
  image.seq = 42;
  std::vector<ImageFeature> features(3);
  features[1].label = 2;
  const FeatureFrame frame = MakeFeatureFrame(image, features, 123999);
  EXPECT_EQ(frame.utime, 123456);
  EXPECT_EQ(frame.image_seq, 42);
  EXPECT_EQ(frame.publish_utime, 123999);
  ASSERT_EQ(frame.features.size(), 3u);
  EXPECT_EQ(frame.features[1].label, 2);
}

TEST(FeatureTrackerTest, SortedUniqueLabels) {
  EXPECT_EQ(SortedUniqueLabels({5, 1, 3}), (std::vector<int>{1, 3, 5}));
  EXPECT_THROW(SortedUniqueLabels({}), std::invalid_argument);
  try {
    SortedUniqueLabels({2, 7, 2});
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "tracker labels: expected unique labels, received 2 twice");
  }
}

}  // namespace
}  // namespace pbvs
