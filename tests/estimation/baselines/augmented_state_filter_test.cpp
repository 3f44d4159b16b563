#include "estimation/baselines/augmented_state_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <stdexcept>

#include "estimation/core/pose_process_model.h"
#include "test_support/orbit_frames.h"
#include "test_support/paper_target.h"
#include "test_support/synthetic_scene.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::PaperLayout;
using test::SyntheticScene;

// A pose state away from gimbal lock with non-zero rates, then beta_O of the paper target.
Eigen::VectorXd TestState() {
  PoseState x_pose;
  x_pose << 0.01, 0.02, -0.03, -0.01, 0.25, 0.005, 0.4, 0.1, -0.3, -0.05, 2.5, 0.2;
  Eigen::VectorXd x(kPoseStateSize + 9);
  x << x_pose, test::PaperModelVector();
  return x;
}

Pose TestX_EkEkm1() {
  return MakePose(RotationFromRpy(Vector3(0.02, -0.01, 0.015)), Vector3(0.004, -0.003, 0.002));
}

TEST(AugmentedTransitionTest, JacobianMatchesCentralDifferences) {
  const double dt = 1.0 / 30.0;
  const Eigen::VectorXd x = TestState();
  for (const std::optional<Pose>& X_EkEkm1 :
       {std::optional<Pose>(), std::optional<Pose>(TestX_EkEkm1())}) {
    Eigen::MatrixXd F;
    AugmentedTransition(x, dt, X_EkEkm1, &F);
    const auto f = [&](const Eigen::VectorXd& state) {
      Eigen::MatrixXd unused;
      return AugmentedTransition(state, dt, X_EkEkm1, &unused);
    };
    const Eigen::MatrixXd F_numeric = test::NumericalJacobian(f, x, 1e-6);
    ASSERT_EQ(F.rows(), x.size());
    ASSERT_EQ(F.cols(), x.size());
    EXPECT_LT((F - F_numeric).cwiseAbs().maxCoeff(), 1e-7) << (X_EkEkm1 ? "ego motion" : "CV");
  }
}

TEST(AugmentedTransitionTest, PosePartIsThePoseEkfsAndTheModelIsConstant) {
  const double dt = 0.05;
  const Eigen::VectorXd x = TestState();
  Eigen::MatrixXd F;
  const Eigen::VectorXd cv = AugmentedTransition(x, dt, std::nullopt, &F);
  const PoseState x_pose = x.head<kPoseStateSize>();
  EXPECT_LT((cv.head<kPoseStateSize>() - PoseTransitionMatrix(dt) * x_pose).norm(), 1e-15);
  EXPECT_EQ(cv.tail(9), x.tail(9));
  PoseCovariance F_pose;
  const Eigen::VectorXd ego = AugmentedTransition(x, dt, TestX_EkEkm1(), &F);
  EXPECT_LT((ego.head<kPoseStateSize>() - EgoMotionTransition(x_pose, TestX_EkEkm1(), dt, &F_pose))
                .norm(),
            1e-15);
  EXPECT_EQ(ego.tail(9), x.tail(9));
  EXPECT_TRUE(F.bottomRows(9).isApprox(
      (Eigen::MatrixXd(9, kPoseStateSize + 9) << Eigen::MatrixXd::Zero(9, kPoseStateSize),
       Eigen::MatrixXd::Identity(9, 9))
          .finished()));
}

TEST(AugmentedTransitionTest, BadInputThrows) {
  Eigen::MatrixXd F;
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { AugmentedTransition(Eigen::VectorXd::Zero(5), 0.1, std::nullopt, &F); },
      {"expected a state of at least 12", "received 5"});
  EXPECT_THROW(AugmentedTransition(TestState(), -0.1, std::nullopt, &F), std::invalid_argument);
}

class AugmentedStateFilterTest : public ::testing::Test {
 protected:
  AugmentedStateFilter MakeFilter(const PoseEkfOptions& options) const {
    return AugmentedStateFilter(scene_.camera(), PaperLayout(), scene_.X_EC(), options);
  }
  SyntheticScene scene_;
};

TEST_F(AugmentedStateFilterTest, InitialCovarianceIsThePoseEkfsAndTheModelStd) {
  PoseEkfOptions options;
  AugmentedStateFilter filter = MakeFilter(options);
  EXPECT_FALSE(filter.initialized());
  filter.Initialize(PoseVector::Zero(), test::PaperModelVector(), 0.004);
  ASSERT_TRUE(filter.initialized());
  const Eigen::MatrixXd& P = filter.covariance();
  EXPECT_DOUBLE_EQ(P(kX, kX), options.initial_position_std * options.initial_position_std);
  EXPECT_DOUBLE_EQ(P(kPsi, kPsi), options.initial_angle_std * options.initial_angle_std);
  EXPECT_DOUBLE_EQ(P(kZDot, kZDot),
                   options.initial_linear_rate_std * options.initial_linear_rate_std);
  EXPECT_DOUBLE_EQ(P(kThetaDot, kThetaDot),
                   options.initial_angular_rate_std * options.initial_angular_rate_std);
  EXPECT_TRUE(filter.model_covariance().isApprox(0.004 * 0.004 * Eigen::MatrixXd::Identity(9, 9)));
  EXPECT_EQ(P.topRightCorner(kPoseStateSize, 9).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(filter.beta_O(), test::PaperModelVector());
}

TEST_F(AugmentedStateFilterTest, PredictionCarriesTheCrossCovarianceAndLeavesTheModelBlock) {
  AugmentedStateFilter filter = MakeFilter(PoseEkfOptions());
  filter.Initialize(PoseVectorFromPose(scene_.X_EO(test::OrbitFrameAt(scene_, 0))),
                    test::PaperModelVector(), 0.004);
  // One update correlates pose and model.
  const View view = test::OrbitFrameAt(scene_, 0);
  ASSERT_TRUE(filter.Update(view.uv_px, view.found).updated);
  const Eigen::MatrixXd P = filter.covariance();
  ASSERT_GT(P.topRightCorner(kPoseStateSize, 9).cwiseAbs().maxCoeff(), 0.0);
  const Eigen::VectorXd x = filter.state();
  const double dt = 1.0 / 30.0;
  filter.PredictWithEgoMotion(dt, TestX_EkEkm1());
  Eigen::MatrixXd F;
  AugmentedTransition(x, dt, TestX_EkEkm1(), &F);
  Eigen::MatrixXd expected = F * P * F.transpose();
  expected.topLeftCorner<kPoseStateSize, kPoseStateSize>() +=
      PoseProcessCovariance(dt, PoseEkfOptions().process_noise);
  EXPECT_LT((filter.covariance() - expected).cwiseAbs().maxCoeff(), 1e-15);
  // The model block is untouched (A1 = I, no process noise); the cross-covariance turns with
  // the pose block: P_xb -> F_pose P_xb.
  EXPECT_EQ(filter.covariance().bottomRightCorner(9, 9), P.bottomRightCorner(9, 9));
  EXPECT_LT((filter.covariance().topRightCorner(kPoseStateSize, 9) -
             F.topLeftCorner(kPoseStateSize, kPoseStateSize) * P.topRightCorner(kPoseStateSize, 9))
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
}

TEST_F(AugmentedStateFilterTest, TheGateJudgesByTheFullInnovationCovariance) {
  PoseEkfOptions options;
  options.pixel_std = 0.05;
  options.gate_chi2 = 13.8;
  const View view = test::OrbitFrameAt(scene_, 0);
  const PoseVector W_EO = PoseVectorFromPose(scene_.X_EO(view));
  View outlier = view;
  outlier.uv_px(0, 2) += 40.0;
  // A fresh filter (2 cm per model coordinate at ~0.25 m is ~60 px, and the initial pose
  // std more): the full innovation covariance holds that uncertainty and 40 px pass.
  AugmentedStateFilter uncertain = MakeFilter(options);
  uncertain.Initialize(W_EO, test::PaperModelVector(), 0.02);
  PoseUpdateResult result = uncertain.Update(outlier.uv_px, outlier.found);
  EXPECT_EQ(result.num_gated, 0);
  EXPECT_EQ(result.num_used, 5);
  // A sure model and a pose settled on 30 frames of the same view: the 40 px are gated.
  AugmentedStateFilter sure = MakeFilter(options);
  sure.Initialize(W_EO, test::PaperModelVector(), 1e-5);
  for (int k = 1; k < 30; ++k) {
    sure.PredictWithEgoMotion(1.0 / 30.0, Pose::Identity());
    ASSERT_TRUE(sure.Update(view.uv_px, view.found).updated);
  }
  sure.PredictWithEgoMotion(1.0 / 30.0, Pose::Identity());
  result = sure.Update(outlier.uv_px, outlier.found);
  EXPECT_EQ(result.num_gated, 1);
  ASSERT_EQ(result.gated.size(), 1u);
  EXPECT_EQ(result.gated[0], 2);
  EXPECT_EQ(result.num_used, 4);
}

TEST_F(AugmentedStateFilterTest, TooFewFeaturesOrBadInputDoNotUpdate) {
  AugmentedStateFilter filter = MakeFilter(PoseEkfOptions());
  const View view = test::OrbitFrameAt(scene_, 0);
  EXPECT_THROW(filter.Predict(0.1), std::logic_error);
  EXPECT_THROW(filter.Update(view.uv_px, view.found), std::logic_error);
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { filter.Initialize(PoseVector::Zero(), Eigen::VectorXd::Zero(8), 0.01); },
      {"expected a model vector of 9 entries", "received 8"});
  EXPECT_THROW(filter.Initialize(PoseVector::Zero(), test::PaperModelVector(), 0.0),
               std::invalid_argument);
  filter.Initialize(PoseVectorFromPose(scene_.X_EO(view)), test::PaperModelVector(), 0.01);
  std::vector<bool> found = view.found;
  found[0] = found[1] = found[2] = false;
  const Eigen::VectorXd x = filter.state();
  const PoseUpdateResult result = filter.Update(view.uv_px, found);
  EXPECT_FALSE(result.updated);
  EXPECT_EQ(filter.state(), x);
  EXPECT_THROW(filter.Update(view.uv_px.leftCols(4), found), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
