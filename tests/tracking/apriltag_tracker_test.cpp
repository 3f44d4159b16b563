#include "tracking/apriltag_tracker.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <vector>

#include "tracking/tracking_test_images.h"

namespace pbvs {
namespace {

using test::TagCentre;
using test::TagHomography;
using test::TagImage;
using test::TagPlacement;

const std::vector<int> kTagLabels = {1, 2, 3, 4, 5};

// A square tag of `size` px centred at `centre`, turned by `angle`, with its far side
// shrunk by `keystone` (a perspective view).
TagPlacement Tag(int id, const Vector2& centre, double size, double angle, double keystone) {
  const double h = 0.5 * size;
  std::vector<Vector2> corners = {
      {-h * (1.0 - keystone), -h}, {h * (1.0 - keystone), -h}, {h, h}, {-h, h}};
  const Eigen::Rotation2Dd rotation(angle);
  for (Vector2& corner : corners) corner = centre + rotation * corner;
  return TagPlacement{id, TagHomography(corners)};
}

std::vector<TagPlacement> FiveTags() {
  return {Tag(1, {120.3, 110.6}, 80.0, 0.0, 0.0), Tag(2, {330.7, 120.2}, 90.0, 0.4, 0.1),
          Tag(3, {520.45, 140.9}, 70.0, -0.7, 0.15), Tag(4, {200.1, 340.35}, 100.0, 2.0, 0.2),
          Tag(5, {450.8, 360.05}, 85.0, 1.1, -0.12)};
}

double ExpectTags(const std::vector<ImageFeature>& features, const std::vector<TagPlacement>& tags,
                  double tolerance_px) {
  EXPECT_EQ(features.size(), kTagLabels.size());
  double worst = 0.0;
  for (size_t i = 0; i < features.size(); ++i) {
    const ImageFeature& feature = features[i];
    EXPECT_EQ(feature.label, kTagLabels[i]);
    const TagPlacement* tag = nullptr;
    for (const TagPlacement& t : tags) {
      if (t.id == feature.label) tag = &t;
    }
    if (tag == nullptr) {
      EXPECT_FALSE(feature.found) << "tag " << feature.label;
      continue;
    }
    EXPECT_TRUE(feature.found) << "tag " << feature.label;
    if (!feature.found) continue;
    const double error = (feature.uv - TagCentre(*tag)).norm();
    EXPECT_LT(error, tolerance_px) << "tag " << feature.label << " at " << feature.uv.transpose()
                                   << ", true " << TagCentre(*tag).transpose();
    worst = std::max(worst, error);
  }
  return worst;
}

TEST(AprilTagTrackerTest, DetectsIdsAndCentresWithinAThirdOfAPixel) {
  AprilTagTracker tracker(kTagLabels, AprilTagTrackerOptions());
  const std::vector<TagPlacement> tags = FiveTags();
  const double worst = ExpectTags(tracker.Track(TagImage(tags), nullptr), tags, 0.3);
  std::cout << "[          ] worst tag centre error " << worst << " px\n";
  EXPECT_EQ(tracker.counters().features_found, 5);
}

TEST(AprilTagTrackerTest, CentresWithNoiseAtBothDecimations) {
  const std::vector<TagPlacement> tags = FiveTags();
  const GrayImage image = TagImage(tags, 2.0, 9);
  for (const double decimate : {1.0, 2.0}) {
    AprilTagTrackerOptions options;
    options.quad_decimate = decimate;
    AprilTagTracker tracker(kTagLabels, options);
    const double worst = ExpectTags(tracker.Track(image, nullptr), tags, 0.3);
    std::cout << "[          ] worst tag centre error, noise sigma 2, quad_decimate " << decimate
              << ": " << worst << " px\n";
  }
}

TEST(AprilTagTrackerTest, AxisAlignedTagAtWholePixelsHasAnExactCentre) {
  // No interpolation at all: tag cell (i, j) is the 8 x 8 block of pixels from
  // (x0 + 8 i, y0 + 8 j), so the tag spans [x0, x0 + 80] and its centre is (x0 + 40, y0 + 40)
  // in the bus convention. This pins the detector's pixel convention independently of the
  // warped rendering.
  constexpr int kCell = 8;
  const int x0 = 200;
  const int y0 = 150;
  cv::Mat image(test::kImageHeight, test::kImageWidth, CV_8UC1, cv::Scalar(150));
  apriltag_family_t* family = tag36h11_create();
  image_u8_t* code = apriltag_to_image(family, 3);
  for (int j = 0; j < code->height; ++j) {
    for (int i = 0; i < code->width; ++i) {
      image(cv::Rect(x0 + kCell * i, y0 + kCell * j, kCell, kCell))
          .setTo(cv::Scalar(code->buf[j * code->stride + i]));
    }
  }
  free(code->buf);
  free(code);
  tag36h11_destroy(family);
  AprilTagTracker tracker({3}, AprilTagTrackerOptions());
  const std::vector<ImageFeature> features = tracker.Track(test::ToGrayImage(image), nullptr);
  ASSERT_EQ(features.size(), 1u);
  ASSERT_TRUE(features[0].found);
  // The tag covers the pixels x0 .. x0 + 79, whose centres are at x0 .. x0 + 79 (pixel-centre
  // convention): its centre is x0 + 39.5. Sharp edges on whole pixels leave the fitted edges
  // a quantisation error of about 0.1 px; the wrong convention would be 0.71 px off.
  EXPECT_LT((features[0].uv - Vector2(x0 + 39.5, y0 + 39.5)).norm(), 0.25)
      << features[0].uv.transpose();
}

TEST(AprilTagTrackerTest, DetectorCentreIsBiasedUnderPerspective) {
  // ViSP's own centre is right head on but not under perspective, hence the default.
  AprilTagTrackerOptions options;
  options.centre = TagCentreMethod::kDetector;
  AprilTagTracker detector_centre(kTagLabels, options);
  AprilTagTracker diagonals(kTagLabels, AprilTagTrackerOptions());
  const std::vector<TagPlacement> tags = FiveTags();
  const GrayImage image = TagImage(tags);
  const std::vector<ImageFeature> biased = detector_centre.Track(image, nullptr);
  const std::vector<ImageFeature> exact = diagonals.Track(image, nullptr);
  ASSERT_TRUE(biased[0].found && exact[0].found);
  EXPECT_LT((biased[0].uv - exact[0].uv).norm(), 0.15) << "tag 1 is seen head on";
  for (size_t i = 1; i < tags.size(); ++i) {
    ASSERT_TRUE(biased[i].found && exact[i].found);
    EXPECT_GT((biased[i].uv - TagCentre(tags[i])).norm(),
              (exact[i].uv - TagCentre(tags[i])).norm());
  }
}

TEST(AprilTagTrackerTest, IgnoresUnconfiguredIdsAndRefusesDuplicates) {
  AprilTagTracker tracker(kTagLabels, AprilTagTrackerOptions());
  std::vector<TagPlacement> tags = FiveTags();
  tags[1].id = 17;  // not a label: ignored, and label 2 is not in view
  tags.push_back(Tag(4, {580.0, 400.0}, 60.0, 0.0, 0.0));  // a second tag 4
  const std::vector<ImageFeature> features = tracker.Track(TagImage(tags), nullptr);
  ASSERT_EQ(features.size(), 5u);
  EXPECT_TRUE(features[0].found);
  EXPECT_FALSE(features[1].found);
  EXPECT_TRUE(features[2].found);
  EXPECT_FALSE(features[3].found) << "two tags 4: which one is the feature is unknown";
  EXPECT_TRUE(features[4].found);
  EXPECT_NE(tracker.diagnostics().find("tag 4 seen 2 times"), std::string::npos)
      << tracker.diagnostics();
}

TEST(AprilTagTrackerTest, CountsLossAndReacquisition) {
  AprilTagTracker tracker(kTagLabels, AprilTagTrackerOptions());
  const std::vector<TagPlacement> tags = FiveTags();
  std::vector<TagPlacement> four(tags.begin(), tags.end() - 1);
  tracker.Track(TagImage(tags), nullptr);
  tracker.Track(TagImage(four), nullptr);
  tracker.Track(TagImage(tags), nullptr);
  EXPECT_EQ(tracker.counters().frames, 3);
  EXPECT_EQ(tracker.counters().lost, 1);
  EXPECT_EQ(tracker.counters().relabelled, 1);
  EXPECT_EQ(tracker.counters().features_found, 14);
}

TEST(AprilTagTrackerTest, RejectsBadLabelsOptionsAndImages) {
  EXPECT_THROW(AprilTagTracker({1, 600}, AprilTagTrackerOptions()), std::invalid_argument);
  AprilTagTrackerOptions options;
  options.quad_decimate = 0.5;
  EXPECT_THROW(AprilTagTracker({1}, options), std::invalid_argument);
  AprilTagTracker tracker({1}, AprilTagTrackerOptions());
  GrayImage image;
  image.width = 10;
  image.height = 10;
  image.pixels.resize(99);
  EXPECT_THROW(tracker.Track(image, nullptr), std::invalid_argument);
}

TEST(QuadDiagonalIntersectionTest, CentreOfAPerspectiveSquare) {
  // The projective image of the square's centre, not the mean of the corners.
  const TagPlacement tag = Tag(0, {100.0, 100.0}, 80.0, 0.3, 0.3);
  std::vector<Vector2> corners;
  for (const auto& p : {Vector2(0, 0), Vector2(10, 0), Vector2(10, 10), Vector2(0, 10)}) {
    const cv::Vec3d q = tag.H * cv::Vec3d(p.x(), p.y(), 1.0);
    corners.emplace_back(q[0] / q[2], q[1] / q[2]);
  }
  Vector2 centre;
  ASSERT_TRUE(QuadDiagonalIntersection(corners[0], corners[1], corners[2], corners[3], &centre));
  EXPECT_LT((centre - TagCentre(tag)).norm(), 1e-9);
  const Vector2 mean = 0.25 * (corners[0] + corners[1] + corners[2] + corners[3]);
  EXPECT_GT((mean - TagCentre(tag)).norm(), 0.5);
  EXPECT_FALSE(QuadDiagonalIntersection(Vector2(0, 0), Vector2(1, 0), Vector2(2, 0), Vector2(3, 0),
                                        &centre));
}

// Prints the per-frame cost (not a pass/fail speed test; it fails only if grossly slow).
TEST(AprilTagTrackerTest, TimingPer640x480Frame) {
  const GrayImage image = TagImage(FiveTags(), 2.0, 3);
  for (const double decimate : {1.0, 2.0}) {
    AprilTagTrackerOptions options;
    options.quad_decimate = decimate;
    AprilTagTracker tracker(kTagLabels, options);
    tracker.Track(image, nullptr);
    constexpr int kFrames = 20;
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < kFrames; ++k) {
      for (const ImageFeature& feature : tracker.Track(image, nullptr)) {
        ASSERT_TRUE(feature.found);
      }
    }
    const double mean_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count() /
        kFrames;
    std::cout << "[          ] AprilTag detection, quad_decimate " << decimate << ": " << mean_ms
              << " ms per 640x480 frame (5 tags, 1 thread)\n";
    EXPECT_LT(mean_ms, 200.0);
  }
}

}  // namespace
}  // namespace pbvs
