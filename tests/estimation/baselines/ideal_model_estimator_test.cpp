#include "estimation/baselines/ideal_model_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "test_support/estimator_contract.h"
#include "test_support/orbit_frames.h"
#include "test_support/paper_target.h"
#include "test_support/synthetic_scene.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::OrbitFrameAt;
using test::PaperLayout;
using test::SyntheticScene;

EstimatorOptions NoiseFreeOptions(bool ego_motion) {
  EstimatorOptions options;
  options.target_plane_height = 0.0;
  options.pose_ekf.pixel_std = 0.05;
  options.pose_ekf.ego_motion = ego_motion;
  return options;
}

IdealModelEstimator MakeIdeal(const SyntheticScene& scene, bool ego_motion) {
  return IdealModelEstimator(scene.camera(), PaperLayout(), scene.X_EC(),
                             NoiseFreeOptions(ego_motion), scene.points_O());
}

TEST(IdealModelEstimatorTest, PoseConvergesFromTheRoughStartWithTheTrueModel) {
  const SyntheticScene scene;
  // With the encoders' motion the prediction is exact; with the paper's constant-velocity
  // model the orbit's accelerations leave a small lag.
  for (const bool ego_motion : {true, false}) {
    IdealModelEstimator estimator = MakeIdeal(scene, ego_motion);
    EXPECT_EQ(estimator.name(), "ideal_model");
    ASSERT_TRUE(estimator.ProcessFrame(OrbitFrameAt(scene, 0)).initialized_now);
    const View first = OrbitFrameAt(scene, 0);
    EXPECT_GT(test::TranslationError(estimator.X_EO(), scene.X_EO(first)), 1e-3);
    const int frames = 4 * 30;
    for (int k = 1; k <= frames; ++k) {
      ASSERT_TRUE(estimator.ProcessFrame(OrbitFrameAt(scene, k)).pose_updated) << "frame " << k;
    }
    const View last = OrbitFrameAt(scene, frames);
    const double tolerance = ego_motion ? 1e-7 : 1e-4;
    EXPECT_LT(test::TranslationError(estimator.X_EO(), scene.X_EO(last)), tolerance)
        << (ego_motion ? "ego motion" : "constant velocity");
    EXPECT_LT(test::RotationError(estimator.X_EO(), scene.X_EO(last)), 10 * tolerance)
        << (ego_motion ? "ego motion" : "constant velocity");
    EXPECT_EQ(estimator.points_O(), scene.points_O());
    EXPECT_EQ(estimator.beta_O(), test::PaperModelVector());
    EXPECT_EQ(estimator.model_covariance(), Eigen::MatrixXd::Zero(9, 9));
    EXPECT_TRUE(estimator.model_converged());
  }
}

TEST(IdealModelEstimatorTest, TheTrueModelIsValidated) {
  const SyntheticScene scene;
  const auto make = [&](const Eigen::Matrix3Xd& points_O) {
    IdealModelEstimator(scene.camera(), PaperLayout(), scene.X_EC(), NoiseFreeOptions(false),
                        points_O);
  };
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { make(Eigen::Matrix3Xd()); }, {"expected the true model as 3 x 5", "received 3 x 0"});
  test::ExpectThrowWithMessage<std::invalid_argument>([&] { make(scene.points_O().leftCols(4)); },
                                                      {"received 3 x 4"});
  Eigen::Matrix3Xd nan_points = scene.points_O();
  nan_points(1, 2) = std::numeric_limits<double>::quiet_NaN();
  test::ExpectThrowWithMessage<std::invalid_argument>([&] { make(nan_points); },
                                                      {"NaN or infinity"});
  // Not in the target frame: the axis feature off the x axis.
  Eigen::Matrix3Xd off_frame = scene.points_O();
  off_frame(1, 0) = 0.001;
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { make(off_frame); }, {"expected the true model in the target frame", "0.001 m"});
}

TEST(IdealModelEstimatorTest, StartFromTakesThePoseAndKeepsTheTrueModel) {
  const SyntheticScene scene;
  IdealModelEstimator estimator = MakeIdeal(scene, true);
  for (int k = 0; k < 10; ++k) estimator.ProcessFrame(OrbitFrameAt(scene, k));
  const View view = OrbitFrameAt(scene, 10);
  estimator.StartFrom(test::PerturbedStart(scene, PaperLayout(), view), view);
  EXPECT_TRUE(estimator.model_converged());
  EXPECT_EQ(estimator.points_O(), scene.points_O());
}

}  // namespace
}  // namespace pbvs
