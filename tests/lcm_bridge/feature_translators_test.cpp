#include "lcm_bridge/feature_translators.h"

#include <limits>

#include <gtest/gtest.h>

#include "lcm_bridge/lcm_test_helpers.h"

namespace pbvs {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A FEATURE_PREDICTION-like frame: windows and std set, one feature predicted out of view.
FeatureFrame MakePrediction() {
  FeatureFrame frame;
  frame.utime = 3'000'033;
  frame.publish_utime = 3'004'100;
  frame.image_seq = 91;
  for (int label : {5, 1, 4, 2, 3}) {
    ImageFeature feature;
    feature.label = label;
    feature.uv = Vector2(100.25 + 40.0 * label, 240.0 - 1.0 / (label + 2.0));
    feature.found = label != 3;
    feature.window_half_size = Vector2(12.0 + label, 9.5);
    feature.std_px = Vector2(0.7 * label, 1.0 / 3.0);
    frame.features.push_back(feature);
  }
  return frame;
}

void ExpectSameFeatures(const FeatureFrame& a, const FeatureFrame& b) {
  EXPECT_EQ(a.utime, b.utime);
  EXPECT_EQ(a.publish_utime, b.publish_utime);
  EXPECT_EQ(a.image_seq, b.image_seq);
  ASSERT_EQ(a.features.size(), b.features.size());
  for (std::size_t i = 0; i < a.features.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(a.features[i].label, b.features[i].label);
    EXPECT_TRUE(a.features[i].uv == b.features[i].uv);
    EXPECT_EQ(a.features[i].found, b.features[i].found);
    EXPECT_TRUE(a.features[i].window_half_size == b.features[i].window_half_size);
    EXPECT_TRUE(a.features[i].std_px == b.features[i].std_px);
  }
}

TEST(FeatureTranslatorsTest, PredictionRoundTripThroughBytesIsExact) {
  const FeatureFrame sent = MakePrediction();
  const image_features_t message = ToLcm(sent);
  EXPECT_EQ(message.num_features, 5);
  EXPECT_EQ(message.features[0].label, 5);  // order kept as sent
  ExpectSameFeatures(FromLcm(test::EncodeDecode(message)), sent);
}

TEST(FeatureTranslatorsTest, MeasurementWithZeroWindowsAndEmptyFramesRoundTrip) {
  FeatureFrame measurement = MakePrediction();
  for (ImageFeature& feature : measurement.features) {
    feature.window_half_size.setZero();
    feature.std_px.setZero();
  }
  ExpectSameFeatures(FromLcm(test::EncodeDecode(ToLcm(measurement))), measurement);
  FeatureFrame empty;
  empty.utime = 17;
  ExpectSameFeatures(FromLcm(test::EncodeDecode(ToLcm(empty))), empty);
}

TEST(FeatureTranslatorsTest, SingleFeatureTranslates) {
  const ImageFeature sent = MakePrediction().features[1];
  const ImageFeature received = FromLcm(test::EncodeDecode(ToLcm(sent)));
  EXPECT_EQ(received.label, sent.label);
  EXPECT_TRUE(received.uv == sent.uv);
  image_feature_t message = ToLcm(sent);
  message.std_v = -1.0;
  EXPECT_REJECTED(FromLcm(message), "image_feature_t.std_v: expected a value >= 0");
}

TEST(FeatureTranslatorsTest, FromLcmRejectsSizeMismatch) {
  image_features_t message = ToLcm(MakePrediction());
  message.num_features = 4;
  EXPECT_REJECTED(FromLcm(message), "image_features_t.features: expected 4 entries");
  message.num_features = -1;
  EXPECT_REJECTED(FromLcm(message), "image_features_t.num_features");
}

TEST(FeatureTranslatorsTest, ANotFoundFeaturesPositionIsIgnoredAndTheFrameKept) {
  image_features_t message = ToLcm(MakePrediction());
  ASSERT_FALSE(message.features[4].found);  // label 3
  message.features[4].u = kNaN;
  message.features[4].v = kInf;
  const FeatureFrame frame = FromLcm(message);
  ASSERT_EQ(frame.features.size(), 5u);
  EXPECT_EQ(frame.features[4].uv, Vector2(0.0, 0.0));
  EXPECT_FALSE(frame.features[4].found);
  EXPECT_TRUE(frame.features[0].found);
  EXPECT_EQ(frame.features[0].uv, MakePrediction().features[0].uv);
}

TEST(FeatureTranslatorsTest, FromLcmRejectsNonFiniteAndNegativeValues) {
  const image_features_t good = ToLcm(MakePrediction());
  image_features_t message = good;
  message.features[2].u = kNaN;
  EXPECT_REJECTED(FromLcm(message), "image_features_t.features[2].u: expected a finite number");
  message = good;
  message.features[0].v = -kInf;
  EXPECT_REJECTED(FromLcm(message), "image_features_t.features[0].v");
  message = good;
  message.features[4].window_half_width = kInf;
  EXPECT_REJECTED(FromLcm(message), "features[4].window_half_width");
  message = good;
  message.features[1].window_half_height = -2.0;
  EXPECT_REJECTED(FromLcm(message), "features[1].window_half_height: expected a value >= 0");
  message = good;
  message.features[3].std_u = kNaN;
  EXPECT_REJECTED(FromLcm(message), "features[3].std_u");
  message = good;
  message.utime = -1;
  EXPECT_REJECTED(FromLcm(message), "image_features_t.utime");
}

TEST(FeatureTranslatorsTest, DuplicateLabelsAreRejectedBothWays) {
  image_features_t message = ToLcm(MakePrediction());
  message.features[3].label = message.features[1].label;
  EXPECT_REJECTED(FromLcm(message),
                  "image_features_t.features[3].label: expected unique labels, received label 1 "
                  "again (first at image_features_t.features[1].label)");
  FeatureFrame frame = MakePrediction();
  frame.features.push_back(frame.features.front());
  EXPECT_REJECTED(ToLcm(frame), "unique labels");
}

TEST(FeatureTranslatorsTest, ToLcmRefusesToSendNaN) {
  FeatureFrame frame = MakePrediction();
  frame.features[0].uv.y() = kNaN;
  EXPECT_REJECTED(ToLcm(frame), "features[0].v: expected a finite number");
  ImageFeature feature = MakePrediction().features[0];
  feature.std_px.x() = kInf;
  EXPECT_REJECTED(ToLcm(feature), "image_feature_t.std_u");
}

}  // namespace
}  // namespace pbvs
