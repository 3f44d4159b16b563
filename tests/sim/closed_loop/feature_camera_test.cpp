#include "sim/closed_loop/feature_camera.h"

#include <cmath>

#include <gtest/gtest.h>

#include "test_support/paper_target.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

TargetConfig PaperTarget() {
  TargetConfig target;
  target.labels = {1, 2, 3, 4, 5};
  target.points_O = test::PaperPointsO();
  target.dot_diameters = {0.006, 0.007, 0.011, 0.008, 0.009};
  target.origin_label = 5;
  target.axis_label = 1;
  target.plane_label = 4;
  return target;
}

// A camera 0.25 m above the target looking straight down (X_EC = identity, so X_BE = X_BC).
Pose LookingDown(const Vector3& above_B) {
  return MakePose(Vector3(1.0, -1.0, -1.0).asDiagonal(), above_B);
}

TEST(FeatureCameraTest, NoiseFreeFeaturesAreTheTrueProjections) {
  FeatureCameraOptions options;
  options.pixel_noise_std = 0.0;
  FeatureCamera camera(CameraIntrinsics(), Pose::Identity(), PaperTarget(), Pose::Identity(),
                       options, 1);
  const Pose X_BE = LookingDown(Vector3(0.03, 0.01, 0.25));
  const FeatureVisibility seen = camera.See(X_BE);
  const FeatureFrame frame = camera.Capture(100, 7, X_BE);
  ASSERT_EQ(frame.features.size(), 5u);
  EXPECT_EQ(frame.utime, 100);
  EXPECT_EQ(frame.image_seq, 7);
  const PinholeCamera pinhole{CameraIntrinsics()};
  for (int j = 0; j < 5; ++j) {
    EXPECT_TRUE(frame.features[j].found);
    EXPECT_EQ(frame.features[j].label, j + 1);
    const Vector2 uv = pinhole.Project(X_BE.inverse() * Vector3(test::PaperPointsO().col(j)));
    EXPECT_LT((frame.features[j].uv - uv).norm(), 1e-12);
    EXPECT_LT((seen.uv_true.col(j) - uv).norm(), 1e-12);
    // The dot's radius in pixels at its depth.
    const double depth = 0.25 - test::PaperPointsO()(2, j);
    EXPECT_NEAR(seen.radius_px[j], 800.0 * 0.5 * PaperTarget().dot_diameters[j] / depth, 1e-9);
  }
}

TEST(FeatureCameraTest, ADotPartlyOutsideTheImageOrTouchingAnotherIsNotFound) {
  FeatureCameraOptions options;
  options.pixel_noise_std = 0.0;
  FeatureCamera camera(CameraIntrinsics(), Pose::Identity(), PaperTarget(), Pose::Identity(),
                       options, 1);
  // Shifted so that feature 1 (x = 63 mm) sits near the right edge: u = 320 + 800 x / 0.25.
  const double x_edge = 0.06334 - (639.0 - 320.0) * 0.25 / 800.0;
  const FeatureVisibility edge = camera.See(LookingDown(Vector3(x_edge + 0.002, 0.0, 0.25)));
  EXPECT_FALSE(edge.found[0]);
  EXPECT_TRUE(edge.found[4]);
  // From far away the dots merge: 8 m up, features 1 and 2 are 15 mm apart (1.5 px) with
  // radii of 0.3 and 0.35 px, their discs less than the 1 px gap apart.
  const FeatureVisibility far = camera.See(LookingDown(Vector3(0.03, 0.01, 8.0)));
  EXPECT_FALSE(far.found[0]);
  EXPECT_FALSE(far.found[1]);
  EXPECT_TRUE(far.found[4]);
}

TEST(FeatureCameraTest, NoiseHasTheConfiguredStdAndTheSeedRepeatsIt) {
  FeatureCameraOptions options;
  options.pixel_noise_std = 0.3;
  const Pose X_BE = LookingDown(Vector3(0.03, 0.01, 0.25));
  FeatureCamera a(CameraIntrinsics(), Pose::Identity(), PaperTarget(), Pose::Identity(), options, 5);
  FeatureCamera b(CameraIntrinsics(), Pose::Identity(), PaperTarget(), Pose::Identity(), options, 5);
  const FeatureVisibility seen = a.See(X_BE);
  double sum_squares = 0.0;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    const FeatureFrame fa = a.Capture(k, k, X_BE), fb = b.Capture(k, k, X_BE);
    for (int j = 0; j < 5; ++j) {
      ASSERT_EQ(fa.features[j].uv, fb.features[j].uv);
      sum_squares += (fa.features[j].uv - seen.uv_true.col(j)).squaredNorm();
    }
  }
  EXPECT_NEAR(std::sqrt(sum_squares / (2.0 * 5 * n)), 0.3, 0.01);
}

TEST(FeatureCameraTest, RejectsBadOptionsAndATargetWithoutDotSizes) {
  FeatureCameraOptions options;
  options.pixel_noise_std = -1.0;
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] {
        FeatureCamera c(CameraIntrinsics(), Pose::Identity(), PaperTarget(), Pose::Identity(),
                        options, 1);
      },
      {"pixel_noise_std", "expected a finite number >= 0 px, received -1"});
  TargetConfig target = PaperTarget();
  target.dot_diameters.pop_back();
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] {
        FeatureCamera c(CameraIntrinsics(), Pose::Identity(), target, Pose::Identity(),
                        FeatureCameraOptions(), 1);
      },
      {"expected 5 points and dot diameters, received 5 and 4"});
}

}  // namespace
}  // namespace pbvs
