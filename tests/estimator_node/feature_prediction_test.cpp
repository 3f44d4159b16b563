#include "estimator_node/feature_prediction.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "estimation/core/model_ekf.h"
#include "geometry/roll_pitch_yaw.h"
#include "test_support/paper_target.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::PaperLayout;
using test::PaperPointsO;

const std::vector<int> kLabels = {1, 2, 3, 4, 5};
const std::vector<double> kNoRadii(5, 0.0);

// The target 0.25 m in front of the camera, moving along the camera's x axis.
PoseEkf MovingFilter(const PoseVector& W_EO_dot) {
  PoseEkf filter(test::TestCamera(), test::TestX_EC(), PoseEkfOptions());
  const Pose X_CO = MakePose(Matrix3::Identity(), Vector3(-0.03, -0.01, 0.25));
  filter.Initialize(PoseVectorFromPose(test::TestX_EC() * X_CO), W_EO_dot);
  return filter;
}

Eigen::Matrix2Xd Project(const PoseVector& W_EO) {
  const Pose X_CO = test::TestX_EC().inverse() * PoseFromVector(W_EO);
  const PinholeCamera camera = test::TestCamera();
  Eigen::Matrix2Xd uv(2, 5);
  for (int j = 0; j < 5; ++j) uv.col(j) = camera.Project(X_CO * PaperPointsO().col(j));
  return uv;
}

TEST(FeaturePredictionTest, PredictsTheConstantVelocityPoseAhead) {
  PoseVector W_dot = PoseVector::Zero();
  W_dot[kPoseX] = 0.1;    // m/s
  W_dot[kPosePsi] = 0.2;  // rad/s
  const PoseEkf filter = MovingFilter(W_dot);
  const double dt = 1.0 / 30.0;
  const FeaturePrediction prediction =
      PredictFeatures(filter, dt, PaperPointsO(), {}, kLabels, kNoRadii, {});
  ASSERT_TRUE(prediction.finite);
  EXPECT_EQ(prediction.num_in_view, 5);
  const Eigen::Matrix2Xd expected = Project(filter.pose() + dt * W_dot);
  const Eigen::Matrix2Xd now = Project(filter.pose());
  ASSERT_EQ(prediction.features.size(), 5u);
  for (int j = 0; j < 5; ++j) {
    const ImageFeature& f = prediction.features[j];
    EXPECT_EQ(f.label, kLabels[j]);
    EXPECT_TRUE(f.found);
    EXPECT_LT((f.uv - expected.col(j)).norm(), 1e-9);
    EXPECT_GT((f.uv - now.col(j)).norm(), 1.0);  // it did move ahead
    EXPECT_GT(f.std_px.x(), filter.options().pixel_std);
    EXPECT_GE(f.window_half_size.x(), 6.0);
    EXPECT_LE(f.window_half_size.x(), 60.0);
  }
  // The filter itself is untouched.
  EXPECT_EQ(filter.pose(), MovingFilter(W_dot).pose());
}

// With ego_motion the rates are the residual, here zero: the prediction is the pose moved
// by the end-effector's own motion alone, X_{E_pred}O = X_{E_pred E_now} X_EO.
TEST(FeaturePredictionTest, PredictsThePoseMovedByTheEndEffectorMotion) {
  const PoseEkf filter = MovingFilter(PoseVector::Zero());
  const Pose X_EpredEnow =
      MakePose(RotationFromRpy(Vector3(0.01, -0.02, 0.015)), Vector3(0.004, -0.003, 0.002));
  const double dt = 1.0 / 30.0;
  const FeaturePrediction prediction = PredictFeaturesWithEgoMotion(
      filter, dt, X_EpredEnow, PaperPointsO(), {}, kLabels, kNoRadii, {});
  ASSERT_TRUE(prediction.finite);
  EXPECT_EQ(prediction.num_in_view, 5);
  const Eigen::Matrix2Xd expected = Project(PoseVectorFromPose(X_EpredEnow * filter.X_EO()));
  const Eigen::Matrix2Xd now = Project(filter.pose());  // where zero rates alone predict
  for (int j = 0; j < 5; ++j) {
    const ImageFeature& f = prediction.features[j];
    EXPECT_TRUE(f.found);
    EXPECT_LT((f.uv - expected.col(j)).norm(), 1e-9);
    EXPECT_GT((f.uv - now.col(j)).norm(), 1.0);
    EXPECT_GT(f.std_px.x(), filter.options().pixel_std);
    EXPECT_TRUE(f.window_half_size.allFinite());
  }
  // The identity motion with zero rates is the constant-velocity prediction.
  const FeaturePrediction still = PredictFeaturesWithEgoMotion(
      filter, dt, Pose::Identity(), PaperPointsO(), {}, kLabels, kNoRadii, {});
  const FeaturePrediction cv =
      PredictFeatures(filter, dt, PaperPointsO(), {}, kLabels, kNoRadii, {});
  for (int j = 0; j < 5; ++j) {
    EXPECT_LT((still.features[j].uv - cv.features[j].uv).norm(), 1e-9);
    EXPECT_LT((still.features[j].std_px - cv.features[j].std_px).norm(), 1e-9);
  }
  EXPECT_EQ(filter.pose(), MovingFilter(PoseVector::Zero()).pose());
}

TEST(FeaturePredictionTest, WindowsFollowTheInnovationStdRadiusAndClamp) {
  PoseEkf filter = MovingFilter(PoseVector::Zero());
  // A tiny covariance: S is nearly R, the window nearly k * pixel_std + margin.
  PoseCovariance P = 1e-14 * PoseCovariance::Identity();
  filter.Initialize(filter.state(), P);
  FeaturePredictionOptions options;
  options.min_half_size_px = 0.0;
  FeaturePrediction prediction =
      PredictFeatures(filter, 0.0, PaperPointsO(), {}, kLabels, kNoRadii, options);
  for (const ImageFeature& f : prediction.features) {
    EXPECT_NEAR(f.std_px.x(), 0.5, 1e-3);
    EXPECT_NEAR(f.window_half_size.x(), 3.0 * 0.5 + 2.0, 1e-2);
  }
  // A 5 mm dot radius at 0.25 m adds 800 * 0.005 / 0.25 = 16 px (depth of each point).
  prediction = PredictFeatures(filter, 0.0, PaperPointsO(), {}, kLabels,
                               std::vector<double>(5, 0.005), options);
  const ImageFeature& origin = prediction.features[4];  // at depth 0.25 m
  EXPECT_NEAR(origin.window_half_size.x(), 3.5 + 16.0, 1e-2);
  // Clamped at both ends.
  options.min_half_size_px = 10.0;
  options.max_half_size_px = 12.0;
  prediction = PredictFeatures(filter, 0.0, PaperPointsO(), {}, kLabels, kNoRadii, options);
  EXPECT_EQ(prediction.features[0].window_half_size.x(), 10.0);
  prediction = PredictFeatures(filter, 0.0, PaperPointsO(), {}, kLabels,
                               std::vector<double>(5, 0.005), options);
  EXPECT_EQ(prediction.features[0].window_half_size.y(), 12.0);
}

TEST(FeaturePredictionTest, ModelCovarianceWidensTheWindows) {
  PoseEkf filter = MovingFilter(PoseVector::Zero());
  filter.Initialize(filter.state(), 1e-14 * PoseCovariance::Identity());  // a certain pose
  ModelEkf model(PaperLayout(), ModelEkfOptions());
  model.Initialize(PaperLayout().ModelVectorFromPoints(PaperPointsO()),
                   1e-4 * Eigen::MatrixXd::Identity(9, 9));  // 1 cm per coordinate
  const std::vector<Matrix3> covariances = model.point_covariances();
  ASSERT_EQ(covariances.size(), 5u);
  // Origin fixed; the axis feature only in X; the plane feature in X and Y.
  EXPECT_EQ(covariances[4], Matrix3::Zero());
  EXPECT_EQ(covariances[0](0, 0), 1e-4);
  EXPECT_EQ(covariances[0](1, 1), 0.0);
  EXPECT_EQ(covariances[3](1, 1), 1e-4);
  EXPECT_EQ(covariances[3](2, 2), 0.0);
  EXPECT_EQ(covariances[1], 1e-4 * Matrix3::Identity());
  FeaturePredictionOptions options;
  options.max_half_size_px = 1000.0;
  const FeaturePrediction without =
      PredictFeatures(filter, 0.0, PaperPointsO(), {}, kLabels, kNoRadii, options);
  const FeaturePrediction with =
      PredictFeatures(filter, 0.0, PaperPointsO(), covariances, kLabels, kNoRadii, options);
  // 1 cm at 0.25 m is 32 px.
  EXPECT_GT(with.features[1].std_px.x(), 25.0);
  EXPECT_LT(without.features[1].std_px.x(), 25.0);
  EXPECT_EQ(with.features[4].std_px, without.features[4].std_px);  // the origin is exact
  options.include_model_covariance = false;
  const FeaturePrediction off =
      PredictFeatures(filter, 0.0, PaperPointsO(), covariances, kLabels, kNoRadii, options);
  EXPECT_EQ(off.features[1].std_px, without.features[1].std_px);
}

TEST(FeaturePredictionTest, PointsBehindTheCameraOrOutsideTheImageAreNotExpected) {
  PoseEkf filter(test::TestCamera(), test::TestX_EC(), PoseEkfOptions());
  // Origin 0.25 m ahead, but the target reaches 0.3 m towards and past the camera.
  const Pose X_CO = MakePose(Matrix3::Identity(), Vector3(0.0, 0.0, 0.25));
  filter.Initialize(PoseVectorFromPose(test::TestX_EC() * X_CO));
  Eigen::Matrix3Xd points = PaperPointsO();
  points.col(1) = Vector3(0.0, 0.0, -0.3);  // behind the camera
  points.col(2) = Vector3(0.5, 0.0, 0.0);   // u = 320 + 800 * 2 = 1920: outside
  const FeaturePrediction prediction =
      PredictFeatures(filter, 0.0, points, {}, kLabels, kNoRadii, {});
  EXPECT_TRUE(prediction.finite);
  EXPECT_EQ(prediction.num_in_view, 3);
  EXPECT_FALSE(prediction.features[1].found);
  EXPECT_EQ(prediction.features[1].uv, Vector2::Zero());
  EXPECT_EQ(prediction.features[1].window_half_size, Vector2::Zero());
  EXPECT_FALSE(prediction.features[2].found);
  EXPECT_NEAR(prediction.features[2].uv.x(), 1920.0, 1e-6);
  EXPECT_GT(prediction.features[2].window_half_size.x(), 0.0);
}

TEST(FeaturePredictionTest, InvalidArgumentsThrow) {
  const PoseEkf filter = MovingFilter(PoseVector::Zero());
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] {
        PredictFeatures(filter, 0.0, PaperPointsO(), {}, {1, 2}, kNoRadii, {});
      },
      {"expected 5 labels", "received 2"});
  EXPECT_THROW(PredictFeatures(filter, -1.0, PaperPointsO(), {}, kLabels, kNoRadii, {}),
               std::invalid_argument);
  const PoseEkf uninitialised(test::TestCamera(), test::TestX_EC(), PoseEkfOptions());
  EXPECT_THROW(PredictFeatures(uninitialised, 0.0, PaperPointsO(), {}, kLabels, kNoRadii, {}),
               std::logic_error);
  FeaturePredictionOptions options;
  options.min_half_size_px = 20.0;
  options.max_half_size_px = 10.0;
  EXPECT_THROW(options.Validate(), std::invalid_argument);
  options = {};
  options.sigma_multiplier = std::nan("");
  EXPECT_THROW(options.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
