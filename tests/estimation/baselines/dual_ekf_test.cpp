#include "estimation/baselines/dual_ekf.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <vector>

#include "estimation/core/model_projection.h"
#include "estimation/core/pose_ekf.h"
#include "test_support/orbit_frames.h"
#include "test_support/paper_target.h"
#include "test_support/synthetic_scene.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ModelError;
using test::OrbitFrameAt;
using test::PaperLayout;
using test::SyntheticScene;

EstimatorOptions NoiseFreeOptions(bool ego_motion) {
  return test::NoiseFreeEstimatorOptions(ego_motion, 0.05);
}

// The truth is a fixed point of the noise-free dual EKF: zero innovations leave both
// filters where they are. (It is not an attractor: from a perturbed start, even 0.1 mm of
// model error or a few mm of pose error, the pose filter absorbs the model's errors and the
// model filter the pose's, and neither returns to the truth; the paper's section IV finding.)
TEST(DualEkfTest, NoiseFreeFromTheTruthStaysExact) {
  const SyntheticScene scene;
  DualEkf estimator(scene.camera(), PaperLayout(), scene.X_EC(), NoiseFreeOptions(true));
  EXPECT_EQ(estimator.name(), "dual");
  const View first = OrbitFrameAt(scene, 0);
  StartEstimate start = test::PerturbedStart(scene, PaperLayout(), first, 0.0);
  start.X_EO = scene.X_EO(first);
  estimator.StartFrom(start, first);
  const int frames = 8 * 30;
  for (int k = 1; k <= frames; ++k) {
    const EstimatorFrameReport report = estimator.ProcessFrame(OrbitFrameAt(scene, k));
    ASSERT_TRUE(report.pose_updated) << "frame " << k;
    EXPECT_EQ(report.num_features_used, 5);
  }
  EXPECT_LT(ModelError(estimator, scene), 1e-12);
  const View last = OrbitFrameAt(scene, frames);
  EXPECT_LT(test::TranslationError(estimator.X_EO(), scene.X_EO(last)), 1e-12);
  EXPECT_LT(test::RotationError(estimator.X_EO(), scene.X_EO(last)), 1e-12);
  // Every frame shrinks the model covariance (P_beta = (I - K H) P_beta, no process noise).
  EXPECT_LT(estimator.model_covariance().diagonal().maxCoeff(), 0.003 * 0.003 * 1e-2);
  EXPECT_EQ(estimator.last_utime(), last.utime);
}

// The model filter's update of one frame, by hand: H = dG/dbeta at the pose x, the
// innovation at x and the start's model, R = sigma^2 I.
Eigen::VectorXd ModelUpdateAt(const SyntheticScene& scene, const StartEstimate& start,
                              const PoseState& x, const View& view, double pixel_std) {
  const TargetLayout layout = PaperLayout();
  const PoseMeasurementModel model(scene.camera(), scene.X_EC());
  const std::vector<int> all{0, 1, 2, 3, 4};
  Eigen::VectorXd predicted;
  Eigen::MatrixXd H_pose;
  model.PredictWithJacobian(x, start.points_O, all, &predicted, &H_pose);
  const Pose X_CO = model.X_CE() * PoseFromVector(PoseVectorOf(x));
  const Eigen::MatrixXd H =
      ModelProjectionJacobian(scene.camera(), layout, X_CO, start.points_O, all);
  const Eigen::MatrixXd P = start.model_std * start.model_std * Eigen::MatrixXd::Identity(9, 9);
  Eigen::MatrixXd S = H * P * H.transpose();
  S.diagonal().array() += pixel_std * pixel_std;
  const Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(view.uv_px.data(), 10);
  return layout.ModelVectorFromPoints(start.points_O) +
         P * H.transpose() * S.ldlt().solve(z - predicted);
}

TEST(DualEkfTest, TheModelFilterUsesThePosePredictionAndThePixelNoiseOnly) {
  const SyntheticScene scene;
  const EstimatorOptions options = NoiseFreeOptions(false);
  DualEkf estimator(scene.camera(), PaperLayout(), scene.X_EC(), options);
  const View first = OrbitFrameAt(scene, 0);
  const View second = OrbitFrameAt(scene, 1);
  const StartEstimate start = test::PerturbedStart(scene, PaperLayout(), first);
  estimator.StartFrom(start, first);
  ASSERT_TRUE(estimator.ProcessFrame(second).pose_updated);
  // The pose filter alone, on the same model.
  PoseEkf pose_ekf(scene.camera(), scene.X_EC(), options.pose_ekf);
  pose_ekf.Initialize(PoseVectorFromPose(start.X_EO));
  pose_ekf.Predict(1e-6 * static_cast<double>(second.utime - first.utime));
  const PoseState x_prior = pose_ekf.state();
  pose_ekf.Update(second.uv_px, second.found, start.points_O);
  EXPECT_LT((estimator.pose() - pose_ekf.pose()).cwiseAbs().maxCoeff(), 1e-12);
  const double sigma = options.pose_ekf.pixel_std;
  const Eigen::VectorXd at_prior = ModelUpdateAt(scene, start, x_prior, second, sigma);
  const Eigen::VectorXd at_updated = ModelUpdateAt(scene, start, pose_ekf.state(), second, sigma);
  EXPECT_LT((estimator.beta_O() - at_prior).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((estimator.beta_O() - at_updated).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(DualEkfTest, InvalidOptionsThrow) {
  const SyntheticScene scene;
  EstimatorOptions options = NoiseFreeOptions(false);
  options.lost_timeout = 0.0;
  EXPECT_THROW(DualEkf(scene.camera(), PaperLayout(), scene.X_EC(), options),
               std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
