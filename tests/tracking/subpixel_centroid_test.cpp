#include "tracking/subpixel_centroid.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "tracking/tracking_test_images.h"

namespace pbvs {
namespace {

using test::Dot;
using test::DotImage;

// The window of a round dot of `diameter` px: moments of a uniform disc, radius^2 / 4.
DotWindow DiscWindow(double diameter, double margin = 2.5) {
  DotWindow window;
  window.moments = Eigen::Matrix2d::Identity() * (0.25 * diameter * diameter / 4.0);
  window.margin = margin;
  return window;
}

TEST(RefineDarkDotCentroidTest, RecoversSubPixelCentreFromAnApproximateOne) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> fraction(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Dot dot{1, Vector2(200.0 + fraction(rng), 150.0 + fraction(rng)), 19.2};
    const GrayImage image = DotImage({dot});
    // Start 0.8 px off, as a thresholded centroid never is.
    const Vector2 start = dot.uv + Vector2(0.8, -0.6);
    const DotCentroid fine =
        RefineDarkDotCentroid(image, start, DiscWindow(dot.diameter_px), 2, 20.0);
    ASSERT_TRUE(fine.ok) << fine.failure;
    EXPECT_LT((fine.centroid - dot.uv).norm(), 0.05);
    EXPECT_NEAR(fine.background, test::kPlateGray, 1.0);
    EXPECT_GT(fine.contrast, 100.0);
  }
}

TEST(RefineDarkDotCentroidTest, UnbiasedUnderNoise) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> fraction(0.0, 1.0);
  Vector2 sum = Vector2::Zero();
  double sum_squared = 0.0;
  constexpr int kTrials = 40;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Dot dot{1, Vector2(300.0 + fraction(rng), 200.0 + fraction(rng)), 25.6};
    const GrayImage image = DotImage({dot}, 2.0, 50 + trial);
    const DotCentroid fine = RefineDarkDotCentroid(image, dot.uv,
                                                   DiscWindow(dot.diameter_px), 2, 20.0);
    ASSERT_TRUE(fine.ok) << fine.failure;
    const Vector2 error = fine.centroid - dot.uv;
    sum += error;
    sum_squared += error.squaredNorm();
  }
  EXPECT_LT((sum / kTrials).norm(), 0.02);
  EXPECT_LT(std::sqrt(sum_squared / kTrials), 0.05);
}

TEST(RefineDarkDotCentroidTest, FailsAtTheBorderAndOnBlankPlate) {
  const Dot dot{1, Vector2(8.0, 100.0), 19.2};
  const GrayImage image = DotImage({dot});
  DotCentroid fine =
      RefineDarkDotCentroid(image, dot.uv, DiscWindow(dot.diameter_px), 2, 20.0);
  EXPECT_FALSE(fine.ok);
  EXPECT_NE(fine.failure.find("leaves the image"), std::string::npos) << fine.failure;
  fine = RefineDarkDotCentroid(image, Vector2(300.0, 300.0), DiscWindow(19.2), 2, 20.0);
  EXPECT_FALSE(fine.ok);
  EXPECT_NE(fine.failure.find("expected a dot contrast >= 20 gray levels"), std::string::npos)
      << fine.failure;
}

TEST(RefineDarkDotCentroidTest, EllipticalWindowStaysOnANarrowSurround) {
  // A dot seen at 60 deg: an ellipse 2:1, on a plate 1.5 of its size, turned 30 deg, on a
  // darker table. A square or round window would reach the table on the ellipse's short side.
  const Vector2 uv(250.37, 180.81);
  cv::Mat image = test::PlateImage();
  image.setTo(cv::Scalar(test::kSimTableGray));
  const cv::RotatedRect plate(cv::Point2f(uv.x(), uv.y()), cv::Size2f(48.f, 24.f),
                              30.f);
  cv::Point2f corners[4];
  plate.points(corners);
  std::vector<cv::Point> polygon;
  for (const cv::Point2f& c : corners)
    polygon.emplace_back(std::lround(c.x * 256), std::lround(c.y * 256));
  cv::fillConvexPoly(image, polygon, cv::Scalar(test::kSimPlateGray), cv::LINE_AA, 8);
  cv::ellipse(
      image,
      cv::RotatedRect(cv::Point2f(uv.x(), uv.y()), cv::Size2f(32.f, 16.f), 30.f),
      cv::Scalar(test::kSimDotGray), cv::FILLED, cv::LINE_AA);
  const GrayImage gray = test::ToGrayImage(image);
  // Moments of a uniform ellipse with semi-axes 16 and 8 along 30 deg.
  const Eigen::Rotation2Dd rotation(M_PI / 6.0);
  DotWindow window;
  window.moments = rotation.toRotationMatrix() * Eigen::Vector2d(64.0, 16.0).asDiagonal() *
                   rotation.toRotationMatrix().transpose();
  window.margin = 2.0;
  const DotCentroid fine =
      RefineDarkDotCentroid(gray, uv + Vector2(0.4, 0.3), window, 2, 20.0);
  ASSERT_TRUE(fine.ok) << fine.failure;
  EXPECT_NEAR(fine.background, test::kSimPlateGray, 1.0) << "the ring must lie on the plate";
  EXPECT_LT((fine.centroid - uv).norm(), 0.1);
}

}  // namespace
}  // namespace pbvs
