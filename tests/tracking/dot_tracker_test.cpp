#include "tracking/dot_tracker.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <random>
#include <stdexcept>
#include <vector>

#include "tracking/tracking_test_images.h"

namespace pbvs {
namespace {

using test::Dot;
using test::DotImage;
using test::kDiametersM;
using test::kLabels;
using test::PaperDots;

DotTracker MakeTracker(const DotTrackerOptions& options = DotTrackerOptions()) {
  return DotTracker(kLabels, kDiametersM, options);
}

const Dot* FindDot(const std::vector<Dot>& dots, int label) {
  for (const Dot& dot : dots) {
    if (dot.label == label) return &dot;
  }
  return nullptr;
}

// Every label of `dots` found at its centre (within tolerance_px) and every other label not
// found; returns the worst centre error.
double ExpectFeatures(const std::vector<ImageFeature>& features, const std::vector<Dot>& dots,
                      double tolerance_px) {
  EXPECT_EQ(features.size(), kLabels.size());
  double worst = 0.0;
  for (size_t i = 0; i < features.size(); ++i) {
    const ImageFeature& feature = features[i];
    EXPECT_EQ(feature.label, kLabels[i]) << "features must come in label order";
    const Dot* dot = FindDot(dots, feature.label);
    if (dot == nullptr) {
      EXPECT_FALSE(feature.found) << "label " << feature.label << " is not in the image";
      continue;
    }
    EXPECT_TRUE(feature.found) << "label " << feature.label;
    if (!feature.found) continue;
    const double error = (feature.uv - dot->uv).norm();
    EXPECT_LT(error, tolerance_px) << "label " << feature.label << " at " << feature.uv.transpose()
                                   << ", true " << dot->uv.transpose();
    worst = std::max(worst, error);
    EXPECT_EQ(feature.window_half_size, Vector2::Zero());
  }
  return worst;
}

FeatureFrame PredictionFor(const std::vector<Dot>& dots, const Vector2& error,
                           double window_half_size) {
  FeatureFrame prediction;
  for (const Dot& dot : dots) {
    ImageFeature feature;
    feature.label = dot.label;
    feature.uv = dot.uv + error;
    feature.found = true;
    feature.window_half_size = Vector2::Constant(window_half_size);
    prediction.features.push_back(feature);
  }
  return prediction;
}

TEST(DotTrackerTest, DetectsAndLabelsAllDotsByArea) {
  DotTracker tracker = MakeTracker();
  const std::vector<Dot> dots = PaperDots();
  ExpectFeatures(tracker.Track(DotImage(dots), nullptr), dots, 0.1);
  EXPECT_EQ(tracker.counters().detections, 1);
  EXPECT_EQ(tracker.counters().features_found, 5);
  EXPECT_EQ(tracker.diagnostics(), "");
}

TEST(DotTrackerTest, LabelsFollowDiametersNotConfigOrder) {
  // The same dots, configured in another order and with the labels permuted: label 30 has
  // the largest dot, label 10 the smallest.
  DotTracker tracker({30, 50, 10, 40, 20}, {0.010, 0.007, 0.006, 0.008, 0.009},
                     DotTrackerOptions());
  std::vector<Dot> dots = PaperDots();
  const std::vector<int> label_by_size = {10, 50, 40, 20, 30};
  for (size_t i = 0; i < dots.size(); ++i) dots[i].label = label_by_size[i];
  const std::vector<ImageFeature> features = tracker.Track(DotImage(dots), nullptr);
  ASSERT_EQ(tracker.labels(), (std::vector<int>{10, 20, 30, 40, 50}));
  for (const ImageFeature& feature : features) {
    ASSERT_TRUE(feature.found);
    EXPECT_LT((feature.uv - FindDot(dots, feature.label)->uv).norm(), 0.1);
  }
}

TEST(DotTrackerTest, CentroidErrorBelowATenthOfAPixelNoiseFree) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> offset(-2.0, 2.0);
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    DotTracker tracker = MakeTracker();
    std::vector<Dot> dots = PaperDots();
    for (Dot& dot : dots) dot.uv += Vector2(offset(rng), offset(rng));
    worst = std::max(worst, ExpectFeatures(tracker.Track(DotImage(dots), nullptr), dots, 0.1));
  }
  std::cout << "[          ] worst noise-free centroid error " << worst << " px\n";
}

TEST(DotTrackerTest, CentroidRmsBelowPointThreePixelWithNoise) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> offset(-2.0, 2.0);
  double sum_squared = 0.0;
  int count = 0;
  for (int trial = 0; trial < 20; ++trial) {
    DotTracker tracker = MakeTracker();
    std::vector<Dot> dots = PaperDots();
    for (Dot& dot : dots) dot.uv += Vector2(offset(rng), offset(rng));
    const std::vector<ImageFeature> features =
        tracker.Track(DotImage(dots, 2.0, 100 + trial), nullptr);
    ExpectFeatures(features, dots, 1.0);
    for (const ImageFeature& feature : features) {
      if (!feature.found) continue;
      sum_squared += (feature.uv - FindDot(dots, feature.label)->uv).squaredNorm();
      ++count;
    }
  }
  ASSERT_EQ(count, 100);
  const double rms = std::sqrt(sum_squared / count);
  std::cout << "[          ] centroid RMS error with noise sigma 2: " << rms << " px\n";
  EXPECT_LT(rms, 0.3);
}

TEST(DotTrackerTest, ThresholdedCentroidWithoutRefinementStillSubPixel) {
  DotTrackerOptions options;
  options.subpixel_refinement = false;
  DotTracker tracker = MakeTracker(options);
  const std::vector<Dot> dots = PaperDots();
  const double worst = ExpectFeatures(tracker.Track(DotImage(dots), nullptr), dots, 0.3);
  std::cout << "[          ] worst vpDot2 (thresholded) centroid error " << worst << " px\n";
}

// The camera sim's scene: every dot on a small plate (1.5 diameters, turned) on a mid-grey
// table, so that a global threshold also takes in the table and a large window sees it.
TEST(DotTrackerTest, DotsOnPlatesOnATableAsInTheCameraSim) {
  for (const double angle : {0.0, 0.5, M_PI / 4.0}) {
    DotTracker tracker = MakeTracker();
    double worst = 0.0;
    for (int k = 0; k < 10; ++k) {
      const std::vector<Dot> dots = PaperDots(Vector2(3.0 * k, -2.0 * k));
      worst = std::max(
          worst, ExpectFeatures(tracker.Track(test::SimLikeDotImage(dots, angle, 2.0, k), nullptr),
                                dots, 0.3));
    }
    EXPECT_EQ(tracker.counters().detections, 1) << "plates turned " << angle << " rad";
    EXPECT_EQ(tracker.counters().features_found, 50) << "plates turned " << angle << " rad";
    std::cout << "[          ] sim-like plates turned " << angle << " rad: worst error " << worst
              << " px\n";
  }
}

TEST(DotTrackerTest, TracksDotsMovingFivePixelsPerFrame) {
  DotTracker tracker = MakeTracker();
  const Vector2 step(4.0, 3.0);  // 5 px per frame
  for (int k = 0; k < 30; ++k) {
    const std::vector<Dot> dots = PaperDots(step * k + Vector2(-60.0, -40.0));
    ExpectFeatures(tracker.Track(DotImage(dots, 2.0, k, k), nullptr), dots, 0.3);
  }
  // Labelled once, then only tracked.
  EXPECT_EQ(tracker.counters().detections, 1);
  EXPECT_EQ(tracker.counters().lost, 0);
  EXPECT_EQ(tracker.counters().features_found, 150);
}

TEST(DotTrackerTest, PredictionsCarryTracksThroughFastMotion) {
  // 24 px per frame: more than any dot's radius, so the last position is outside the dot.
  const Vector2 step(24.0, 0.0);
  DotTracker without = MakeTracker();
  DotTracker with = MakeTracker();
  for (int k = 0; k < 10; ++k) {
    const std::vector<Dot> dots = PaperDots(step * k + Vector2(-100.0, 0.0));
    const GrayImage image = DotImage(dots, 2.0, k, k);
    ExpectFeatures(without.Track(image, nullptr), dots, 0.3);
    // The estimator's prediction: 1.5 px off, 8 px windows.
    const FeatureFrame prediction = PredictionFor(dots, Vector2(1.5, -1.0), 8.0);
    ExpectFeatures(with.Track(image, k == 0 ? nullptr : &prediction), dots, 0.3);
  }
  EXPECT_EQ(with.counters().detections, 1);
  EXPECT_EQ(with.counters().lost, 0);
  // Without predictions every frame needed a new detection (and still labelled right).
  EXPECT_GT(without.counters().detections, 5);
}

TEST(DotTrackerTest, PredictionWindowFindsALostDot) {
  DotTracker tracker = MakeTracker();
  std::vector<Dot> dots = PaperDots();
  ExpectFeatures(tracker.Track(DotImage(dots), nullptr), dots, 0.1);
  // Dot 1 is hidden for a frame: lost, the others tracked.
  std::vector<Dot> four(dots.begin() + 1, dots.end());
  ExpectFeatures(tracker.Track(DotImage(four), nullptr), four, 0.1);
  // It comes back 30 px away, beyond max_motion, with a prediction: its window finds it, and
  // no full detection is needed even though dots 2..5 also jumped.
  for (Dot& dot : dots) dot.uv += Vector2(0.0, 30.0);
  const FeatureFrame prediction = PredictionFor(dots, Vector2(-2.0, 1.0), 10.0);
  const int64_t detections = tracker.counters().detections;
  ExpectFeatures(tracker.Track(DotImage(dots), &prediction), dots, 0.1);
  EXPECT_EQ(tracker.counters().detections, detections);
  EXPECT_EQ(tracker.counters().relabelled, 1);
}

TEST(DotTrackerTest, WrongPredictionNeverGivesAWrongLabel) {
  DotTracker tracker = MakeTracker();
  const std::vector<Dot> dots = PaperDots();
  ExpectFeatures(tracker.Track(DotImage(dots), nullptr), dots, 0.1);
  // The prediction swaps labels 4 and 5 (a diverged estimator): a track may not follow it
  // onto the other dot. The dots are re-detected by area instead.
  FeatureFrame prediction = PredictionFor(dots, Vector2::Zero(), 10.0);
  std::swap(prediction.features[3].uv, prediction.features[4].uv);
  for (int k = 0; k < 3; ++k) {
    const std::vector<ImageFeature> features = tracker.Track(DotImage(dots), &prediction);
    for (const ImageFeature& feature : features) {
      if (feature.found) {
        EXPECT_LT((feature.uv - FindDot(dots, feature.label)->uv).norm(), 0.1);
      }
    }
  }
}

TEST(DotTrackerTest, AmbiguousAreasAreNotFoundRatherThanGuessed) {
  DotTracker tracker = MakeTracker();
  std::vector<Dot> dots = PaperDots();
  dots[1].diameter_px = dots[0].diameter_px * 1.03;  // area ratio 1.06 < 1.12
  for (int k = 0; k < 3; ++k) {
    for (const ImageFeature& feature : tracker.Track(DotImage(dots), nullptr)) {
      EXPECT_FALSE(feature.found) << "label " << feature.label;
    }
  }
  EXPECT_EQ(tracker.counters().detection_refusals, 3);
  EXPECT_NE(tracker.diagnostics().find("expected consecutive dot area ratios >= 1.12"),
            std::string::npos)
      << tracker.diagnostics();
}

TEST(DotTrackerTest, WrongDotCountLabelsNothing) {
  DotTracker tracker = MakeTracker();
  std::vector<Dot> dots = PaperDots();
  dots.erase(dots.begin() + 2);
  for (const ImageFeature& feature : tracker.Track(DotImage(dots), nullptr)) {
    EXPECT_FALSE(feature.found) << "label " << feature.label;
  }
  EXPECT_NE(tracker.diagnostics().find("expected 5 dots, received 4"), std::string::npos)
      << tracker.diagnostics();
  // An extra dark blob is as bad as a missing one.
  dots = PaperDots();
  dots.push_back({99, Vector2(560.5, 420.5), 24.0});
  for (const ImageFeature& feature : tracker.Track(DotImage(dots), nullptr)) {
    EXPECT_FALSE(feature.found) << "label " << feature.label;
  }
}

TEST(DotTrackerTest, RemovedDotIsNotFoundAndTheOthersStayRight) {
  DotTracker tracker = MakeTracker();
  const std::vector<Dot> dots = PaperDots();
  ExpectFeatures(tracker.Track(DotImage(dots), nullptr), dots, 0.1);
  std::vector<Dot> without_3 = dots;
  without_3.erase(without_3.begin() + 2);
  for (int k = 1; k < 4; ++k) {
    ExpectFeatures(tracker.Track(DotImage(without_3, 2.0, k), nullptr), without_3, 0.3);
  }
  EXPECT_EQ(tracker.counters().lost, 1);
  // Back in view: the next detection labels it again.
  ExpectFeatures(tracker.Track(DotImage(dots), nullptr), dots, 0.1);
  EXPECT_EQ(tracker.counters().relabelled, 1);
}

TEST(DotTrackerTest, DotLeavingTheImageIsLost) {
  DotTracker tracker = MakeTracker();
  std::vector<Dot> dots = PaperDots();
  bool lost = false;
  for (int k = 0; k < 40; ++k) {
    const std::vector<ImageFeature> features = tracker.Track(DotImage(dots), nullptr);
    // Dot 1 (at u ~ 150) moves left off the image; the others stay.
    const double left_edge = dots[0].uv.x() - 0.5 * dots[0].diameter_px;
    if (left_edge > 3.0) {
      EXPECT_TRUE(features[0].found) << "frame " << k;
      if (features[0].found) {
        EXPECT_LT((features[0].uv - dots[0].uv).norm(), 0.1) << "frame " << k;
      }
    }
    if (!features[0].found) lost = true;
    for (size_t i = 1; i < features.size(); ++i) {
      EXPECT_TRUE(features[i].found) << "frame " << k << " label " << features[i].label;
    }
    dots[0].uv.x() -= 5.0;
  }
  EXPECT_TRUE(lost);
}

TEST(DotTrackerTest, ResetStartsOverWithADetection) {
  DotTracker tracker = MakeTracker();
  const std::vector<Dot> dots = PaperDots();
  tracker.Track(DotImage(dots), nullptr);
  tracker.Reset();
  ExpectFeatures(tracker.Track(DotImage(dots), nullptr), dots, 0.1);
  EXPECT_EQ(tracker.counters().detections, 2);
}

TEST(DotTrackerTest, RejectsMalformedImages) {
  DotTracker tracker = MakeTracker();
  GrayImage image = DotImage(PaperDots());
  image.pixels.pop_back();
  EXPECT_THROW(tracker.Track(image, nullptr), std::invalid_argument);
}

TEST(DotTrackerTest, RefusesDiametersTooCloseToLabel) {
  try {
    DotTracker({1, 2}, {0.0060, 0.0062}, DotTrackerOptions());
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("area ratio >= area_ratio_threshold"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(DotTracker({1, 2}, {0.006}, DotTrackerOptions()), std::invalid_argument);
  EXPECT_THROW(DotTracker({1, 1}, {0.006, 0.008}, DotTrackerOptions()), std::invalid_argument);
}

TEST(DotTrackerOptionsTest, ValidateNamesTheOption) {
  DotTrackerOptions options;
  options.area_ratio_threshold = 0.9;
  try {
    options.Validate();
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "DotTrackerOptions.area_ratio_threshold: expected a ratio > 1, received 0.9");
  }
  options = DotTrackerOptions();
  options.threshold = 300;
  EXPECT_THROW(options.Validate(), std::invalid_argument);
}

// Not a pass/fail speed test (machines differ); it prints the per-frame cost and only fails
// on something grossly wrong.
TEST(DotTrackerTest, TimingWithPredictionWindows) {
  DotTracker tracker = MakeTracker();
  constexpr int kFrames = 200;
  std::vector<GrayImage> images;
  std::vector<FeatureFrame> predictions;
  for (int k = 0; k < kFrames; ++k) {
    const std::vector<Dot> dots = PaperDots(Vector2(0.25 * (k % 40), 0.2 * (k % 40)));
    images.push_back(DotImage(dots, 2.0, k, k));
    predictions.push_back(PredictionFor(dots, Vector2(0.3, -0.2), 8.0));
  }
  tracker.Track(images[0], nullptr);
  double worst_ms = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 1; k < kFrames; ++k) {
    const auto frame_start = std::chrono::steady_clock::now();
    const std::vector<ImageFeature> features = tracker.Track(images[k], &predictions[k]);
    worst_ms = std::max(worst_ms, std::chrono::duration<double, std::milli>(
                                      std::chrono::steady_clock::now() - frame_start)
                                      .count());
    for (const ImageFeature& feature : features) ASSERT_TRUE(feature.found) << "frame " << k;
  }
  const double mean_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() /
      (kFrames - 1);
  std::cout << "[          ] dot tracking with predictions: mean " << mean_ms << " ms, max "
            << worst_ms << " ms per 640x480 frame (5 dots)\n";
  EXPECT_EQ(tracker.counters().detections, 1);
  EXPECT_LT(mean_ms, 20.0);

  // For comparison: a full detection and labelling on every frame.
  const auto detect_start = std::chrono::steady_clock::now();
  for (int k = 1; k < kFrames; ++k) {
    tracker.Reset();
    tracker.Track(images[k], nullptr);
  }
  const double detect_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - detect_start)
          .count() /
      (kFrames - 1);
  std::cout << "[          ] dot detection and labelling from scratch: mean " << detect_ms
            << " ms per frame\n";
  EXPECT_LT(detect_ms, 50.0);
}

}  // namespace
}  // namespace pbvs
