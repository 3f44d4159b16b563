#include "tracking/dot_detection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tracking/tracking_test_images.h"

namespace pbvs {
namespace {

using test::Dot;
using test::DotImage;
using test::PaperDots;

TEST(OtsuThresholdTest, SplitsPlateAndDots) {
  const int threshold = OtsuThreshold(DotImage(PaperDots(), 2.0));
  EXPECT_GT(threshold, test::kDotGray + 10);
  EXPECT_LT(threshold, test::kPlateGray - 10);
}

TEST(OtsuThresholdTest, UniformImageGivesZero) {
  GrayImage image;
  image.width = 4;
  image.height = 3;
  image.pixels.assign(12, 90);
  EXPECT_EQ(OtsuThreshold(image), 0);
}

TEST(FindDarkBlobsTest, FindsEachDotWithItsAreaAndBox) {
  const std::vector<Dot> dots = PaperDots();
  const GrayImage image = DotImage(dots);
  const int threshold = (test::kDotGray + test::kPlateGray) / 2;
  const std::vector<DarkBlob> blobs = FindDarkBlobs(image, ImageRect(image), threshold, 10, 1e6);
  ASSERT_EQ(blobs.size(), dots.size());
  for (const Dot& dot : dots) {
    // The blob whose centroid is at the dot's centre.
    const Vector2 expected = dot.uv;
    const DarkBlob* match = nullptr;
    for (const DarkBlob& blob : blobs) {
      if ((blob.centroid - expected).norm() < 0.3) match = &blob;
    }
    ASSERT_NE(match, nullptr) << "label " << dot.label;
    // The dot's area as drawn (OpenCV's anti-aliased discs come out about half a pixel wider
    // in radius than asked): its integrated darkness.
    double drawn_area = 0.0;
    for (int v = match->v_min - 3; v <= match->v_max + 3; ++v) {
      for (int u = match->u_min - 3; u <= match->u_max + 3; ++u) {
        drawn_area += static_cast<double>(test::kPlateGray - image.pixels[v * image.width + u]) /
                      (test::kPlateGray - test::kDotGray);
      }
    }
    EXPECT_NEAR(match->area, drawn_area, 0.03 * drawn_area) << "label " << dot.label;
    EXPECT_NEAR(match->bbox_width(), 2.0 * std::sqrt(drawn_area / M_PI), 1.5);
    EXPECT_NEAR(match->fill_ratio(), M_PI / 4.0, 0.06);
    EXPECT_LT(match->aspect_ratio(), 1.1);
    EXPECT_FALSE(match->touches_border);
  }
}

TEST(FindDarkBlobsTest, RegionOfInterestAndAreaLimits) {
  const std::vector<Dot> dots = PaperDots();
  const GrayImage image = DotImage(dots);
  // A window around dot 1 cutting its right half off: one blob, touching the window border.
  const Vector2 c = dots[0].uv;
  const PixelRect half{static_cast<int>(c.x()) - 20, static_cast<int>(c.y()) - 20,
                       static_cast<int>(c.x()), static_cast<int>(c.y()) + 20};
  std::vector<DarkBlob> blobs = FindDarkBlobs(image, half, 120, 10, 1e6);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_TRUE(blobs[0].touches_border);
  // Area limits drop the smallest and the largest dot.
  blobs = FindDarkBlobs(image, ImageRect(image), 120, 350, 750);
  EXPECT_EQ(blobs.size(), 3u);
  // A window entirely outside the image is empty.
  EXPECT_TRUE(FindDarkBlobs(image, PixelRect{-50, -50, -10, -10}, 120, 1, 1e6).empty());
}

TEST(LabelByAreaRankTest, KthSmallestAreaGetsKthSmallestDiameter) {
  const std::vector<int> labels = {7, 3, 9};
  const std::vector<double> diameters = {0.008, 0.010, 0.006};  // 9 < 7 < 3
  const AreaRankLabelling labelling =
      LabelByAreaRank({500.0, 300.0, 800.0}, labels, diameters, 1.2);
  ASSERT_TRUE(labelling.ok) << labelling.refusal;
  EXPECT_EQ(labelling.labels, (std::vector<int>{7, 9, 3}));
  EXPECT_NEAR(labelling.min_area_ratio, 1.6, 1e-12);
}

TEST(LabelByAreaRankTest, RefusesAmbiguousAreasAndWrongCounts) {
  const std::vector<int> labels = {1, 2, 3};
  const std::vector<double> diameters = {0.006, 0.008, 0.010};
  AreaRankLabelling labelling = LabelByAreaRank({300.0, 320.0, 800.0}, labels, diameters, 1.12);
  EXPECT_FALSE(labelling.ok);
  EXPECT_NE(labelling.refusal.find("expected consecutive dot area ratios >= 1.12, received"),
            std::string::npos)
      << labelling.refusal;
  labelling = LabelByAreaRank({300.0, 800.0}, labels, diameters, 1.12);
  EXPECT_FALSE(labelling.ok);
  EXPECT_EQ(labelling.refusal, "expected 3 dots, received 2");
}

}  // namespace
}  // namespace pbvs
