#include "evaluation/track_continuity.h"

#include <gtest/gtest.h>

namespace pbvs {
namespace {

ImageFeature Feature(int label, bool found, double u, double window = 0.0) {
  ImageFeature feature;
  feature.label = label;
  feature.found = found;
  feature.uv = Vector2(u, 100.0);
  feature.window_half_size = Vector2::Constant(window);
  return feature;
}

FeatureFrame Frame(int64_t seq, std::vector<ImageFeature> features) {
  FeatureFrame frame;
  frame.utime = 1000 * seq;
  frame.image_seq = seq;
  frame.features = std::move(features);
  return frame;
}

TEST(TrackContinuityTest, CountsLossesAndReacquisitionsFromTheFirstCompleteFrame) {
  const std::vector<FeatureFrame> features = {
      Frame(1, {Feature(1, true, 10), Feature(2, false, 0)}),  // start-up: not counted
      Frame(2, {Feature(1, true, 10), Feature(2, true, 20)}),
      Frame(3, {Feature(1, false, 0), Feature(2, true, 20)}),
      Frame(4, {Feature(1, false, 0), Feature(2, false, 0)}),
      Frame(5, {Feature(1, true, 10), Feature(2, true, 20)}),
  };
  const TrackContinuity result = EvaluateTrackContinuity(features, {});
  EXPECT_EQ(result.frames, 4);
  EXPECT_EQ(result.frames_with_missing, 2);
  EXPECT_EQ(result.missing, 3);
  EXPECT_EQ(result.losses, 2);
  EXPECT_EQ(result.reacquisitions, 2);
  EXPECT_EQ(result.frames_predicted, 0);
  EXPECT_EQ(result.prediction_error_px.count, 0);
}

TEST(TrackContinuityTest, StartsAtFromUtime) {
  const std::vector<FeatureFrame> features = {
      Frame(1, {Feature(1, true, 10)}), Frame(2, {Feature(1, false, 0)}),
      Frame(3, {Feature(1, true, 10)}), Frame(4, {Feature(1, true, 10)})};
  const TrackContinuity result = EvaluateTrackContinuity(features, {}, 2000);
  EXPECT_EQ(result.frames, 2);
  EXPECT_EQ(result.losses, 0);
  EXPECT_EQ(result.reacquisitions, 0);
}

TEST(TrackContinuityTest, ComparesEachPredictionWithTheImageItWasMadeFor) {
  const std::vector<FeatureFrame> features = {
      Frame(1, {Feature(1, true, 10), Feature(2, true, 20)}),
      Frame(2, {Feature(1, true, 13), Feature(2, false, 0)}),
  };
  const std::vector<FeatureFrame> predictions = {
      Frame(2, {Feature(1, true, 10, 6.0), Feature(2, true, 20, 6.0)}),
      Frame(7, {Feature(1, true, 0, 6.0)}),  // no such image
  };
  const TrackContinuity result = EvaluateTrackContinuity(features, predictions);
  EXPECT_EQ(result.frames_predicted, 1);
  ASSERT_EQ(result.prediction_error_px.count, 1);
  EXPECT_DOUBLE_EQ(result.prediction_error_px.max, 3.0);
  EXPECT_DOUBLE_EQ(result.window_fraction.max, 0.5);
  EXPECT_EQ(result.outside_window, 0);
  EXPECT_EQ(result.predicted_lost, 1);
  EXPECT_EQ(result.losses, 1);
}

TEST(TrackContinuityTest, FlagsFeaturesMeasuredOutsideTheirWindow) {
  const std::vector<FeatureFrame> features = {Frame(1, {Feature(1, true, 10)}),
                                              Frame(2, {Feature(1, true, 30)})};
  const std::vector<FeatureFrame> predictions = {Frame(2, {Feature(1, true, 10, 8.0)})};
  const TrackContinuity result = EvaluateTrackContinuity(features, predictions);
  EXPECT_EQ(result.outside_window, 1);
  EXPECT_DOUBLE_EQ(result.window_fraction.max, 2.5);
}

}  // namespace
}  // namespace pbvs
