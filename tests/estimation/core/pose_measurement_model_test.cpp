#include "estimation/core/pose_measurement_model.h"

#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "test_support/paper_target.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::NumericalJacobian;
using test::PaperPointsO;
using test::TestCamera;
using test::TestX_EC;

// A state whose target is 0.25 m in front of the test camera, with non-zero rates.
PoseState StateInView(std::mt19937* rng) {
  std::uniform_real_distribution<double> small(-0.3, 0.3);
  const Pose X_CO = MakePose(RotationFromRpy(Vector3(small(*rng), small(*rng), small(*rng))),
                             Vector3(0.1 * small(*rng), 0.1 * small(*rng), 0.25));
  PoseVector W_dot;
  for (int i = 0; i < 6; ++i) W_dot[i] = small(*rng);
  return PoseStateFrom(PoseVectorFromPose(TestX_EC() * X_CO), W_dot);
}

TEST(PoseMeasurementModelTest, PredictProjectsThroughTheHandEyeCalibration) {
  const PoseMeasurementModel model(TestCamera(), TestX_EC());
  std::mt19937 rng(51);
  const PoseState x = StateInView(&rng);
  const Pose X_CO = TestX_EC().inverse() * PoseFromVector(PoseVectorOf(x));
  const Eigen::Matrix2Xd uv = model.Predict(x, PaperPointsO());
  for (int j = 0; j < 5; ++j) {
    EXPECT_TRUE(uv.col(j).isApprox(TestCamera().Project(X_CO * PaperPointsO().col(j)), 1e-12));
  }
}

TEST(PoseMeasurementModelTest, JacobianMatchesCentralFiniteDifferencesOverAllStates) {
  const PoseMeasurementModel model(TestCamera(), TestX_EC());
  const std::vector<int> indices = {0, 1, 2, 3, 4};
  std::mt19937 rng(52);
  for (int trial = 0; trial < 20; ++trial) {
    const PoseState x = StateInView(&rng);
    Eigen::VectorXd predicted;
    Eigen::MatrixXd H;
    model.PredictWithJacobian(x, PaperPointsO(), indices, &predicted, &H);
    ASSERT_EQ(H.rows(), 10);
    ASSERT_EQ(H.cols(), kPoseStateSize);
    const Eigen::MatrixXd numerical = NumericalJacobian(
        [&](const Eigen::VectorXd& state) -> Eigen::VectorXd {
          const Eigen::Matrix2Xd uv = model.Predict(state, PaperPointsO());
          return Eigen::Map<const Eigen::VectorXd>(uv.data(), uv.size());
        },
        x, 1e-7);
    EXPECT_LT((H - numerical).cwiseAbs().maxCoeff(), 1e-5 * numerical.cwiseAbs().maxCoeff())
        << "analytic\n" << H << "\nnumerical\n" << numerical;
    for (const int rate : {kXDot, kYDot, kZDot, kPhiDot, kThetaDot, kPsiDot}) {
      EXPECT_EQ(H.col(rate).norm(), 0.0) << "rate column " << rate;
    }
    for (const int pose : {kX, kY, kZ, kPhi, kTheta, kPsi}) {
      EXPECT_GT(H.col(pose).norm(), 1.0) << "pose column " << pose;
    }
  }
}

TEST(PoseMeasurementModelTest, SubsetOfFeaturesStacksInTheGivenOrder) {
  const PoseMeasurementModel model(TestCamera(), TestX_EC());
  std::mt19937 rng(53);
  const PoseState x = StateInView(&rng);
  Eigen::VectorXd all_predicted, predicted;
  Eigen::MatrixXd all_H, H;
  model.PredictWithJacobian(x, PaperPointsO(), {0, 1, 2, 3, 4}, &all_predicted, &all_H);
  model.PredictWithJacobian(x, PaperPointsO(), {3, 0}, &predicted, &H);
  ASSERT_EQ(predicted.size(), 4);
  EXPECT_TRUE(predicted.head<2>().isApprox(all_predicted.segment<2>(6)));
  EXPECT_TRUE(predicted.tail<2>().isApprox(all_predicted.segment<2>(0)));
  EXPECT_TRUE(H.topRows(2).isApprox(all_H.middleRows(6, 2)));
  EXPECT_TRUE(H.bottomRows(2).isApprox(all_H.topRows(2)));
  const Eigen::Matrix2Xd uv = model.Predict(x, PaperPointsO());
  EXPECT_TRUE(all_predicted.isApprox(Eigen::Map<const Eigen::VectorXd>(uv.data(), 10)));
}

TEST(PoseMeasurementModelTest, PointBehindTheCameraThrowsDomainError) {
  const PoseMeasurementModel model(TestCamera(), TestX_EC());
  // The target behind the camera: X_CO with z = -0.25.
  const Pose X_CO = MakePose(Matrix3::Identity(), Vector3(0, 0, -0.25));
  const PoseState x =
      PoseStateFrom(PoseVectorFromPose(TestX_EC() * X_CO), PoseVector::Zero());
  EXPECT_THROW(model.Predict(x, PaperPointsO()), std::domain_error);
  Eigen::VectorXd predicted;
  Eigen::MatrixXd H;
  EXPECT_THROW(model.PredictWithJacobian(x, PaperPointsO(), {0, 1}, &predicted, &H),
               std::domain_error);
}

}  // namespace
}  // namespace pbvs
