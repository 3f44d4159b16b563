#include "estimation/core/base_point_measurement.h"

#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support/paper_target.h"
#include "test_support/synthetic_scene.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::NumericalJacobian;
using test::PaperLayout;
using test::PaperModelVector;
using test::SyntheticScene;

TEST(BasePointOutputJacobianTest, MatchesFiniteDifferencesInModelAndPose) {
  const TargetLayout layout = PaperLayout();
  std::mt19937 rng(71);
  for (const std::vector<int>& indices :
       {std::vector<int>{0, 1, 2, 3, 4}, std::vector<int>{4, 1}, std::vector<int>{2, 0, 3}}) {
    const Pose X_BO = test::RandomPose(&rng, 0.3);
    const Eigen::VectorXd beta = PaperModelVector();
    const Eigen::MatrixXd H = BasePointOutputJacobian(layout, X_BO, beta, indices);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(15);
    x.head(9) = beta;
    const Eigen::MatrixXd numerical = NumericalJacobian(
        [&](const Eigen::VectorXd& state) {
          return BasePointOutput(layout, PerturbTargetPose(X_BO, state.tail<6>()), state.head(9),
                                 indices);
        },
        x, 1e-6);
    ASSERT_EQ(H.rows(), 3 * static_cast<int>(indices.size()));
    ASSERT_EQ(H.cols(), 15);
    EXPECT_LT((H - numerical).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(BasePointOutputTest, TheOriginIsTheTargetPosition) {
  const TargetLayout layout = PaperLayout();
  std::mt19937 rng(72);
  const Pose X_BO = test::RandomPose(&rng, 0.3);
  const Eigen::VectorXd output =
      BasePointOutput(layout, X_BO, PaperModelVector(), {layout.origin_index(), 0});
  EXPECT_TRUE(output.head<3>().isApprox(X_BO.translation(), 1e-15));
  EXPECT_TRUE(output.tail<3>().isApprox(X_BO * test::PaperPointsO().col(0), 1e-14));
}

TEST(PerturbTargetPoseTest, ZeroIsIdentityAndTranslationIsInO) {
  std::mt19937 rng(73);
  const Pose X_BO = test::RandomPose(&rng, 0.3);
  EXPECT_TRUE(PerturbTargetPose(X_BO, TargetPoseDelta::Zero()).isApprox(X_BO, 1e-15));
  TargetPoseDelta delta = TargetPoseDelta::Zero();
  delta[kDeltaTranslation] = 0.01;
  const Pose moved = PerturbTargetPose(X_BO, delta);
  EXPECT_TRUE(
      (moved.translation() - X_BO.translation()).isApprox(0.01 * X_BO.linear().col(0), 1e-14));
}

TEST(BasePointMeasurementTest, ExactViewsGiveTheTruePointsInTheBase) {
  const SyntheticScene scene;
  const TargetLayout layout = PaperLayout();
  const View previous = scene.ViewFrom(scene.OrbitX_BC(0.0), 1);
  View current = scene.ViewFrom(scene.OrbitX_BC(0.6, 0.08, 0.22), 2);
  current.found[1] = false;  // feature 2 (not a frame feature) missing
  ModelMeasurement measurement;
  ModelSkip why;
  ASSERT_TRUE(BuildModelMeasurement(scene.camera(), layout, scene.X_EC(), previous, current,
                                    {0.5, 0.0}, &measurement, &why))
      << why.reason;
  const BasePointMeasurement in_B = BasePointMeasurementOf(measurement);
  // Every triangulated point, the origin feature included.
  EXPECT_EQ(in_B.point_indices, (std::vector<int>{0, 2, 3, 4}));
  const Eigen::VectorXd expected =
      BasePointOutput(layout, scene.X_BO(), PaperModelVector(), in_B.point_indices);
  EXPECT_LT((in_B.p_B - expected).cwiseAbs().maxCoeff(), 1e-12);
  // Each block is the point's covariance turned into B: same trace, symmetric.
  ASSERT_EQ(in_B.covariance.rows(), 12);
  for (int k = 0; k < 4; ++k) {
    const Matrix3 block = in_B.covariance.block<3, 3>(3 * k, 3 * k);
    const Matrix3& in_E = measurement.point_covariances[in_B.point_indices[k]];
    EXPECT_NEAR(block.trace(), in_E.trace(), 1e-18);
    EXPECT_LT((block - block.transpose()).cwiseAbs().maxCoeff(), 1e-20);
  }
  EXPECT_EQ((in_B.covariance.block<3, 3>(0, 3).norm()), 0.0);
}

}  // namespace
}  // namespace pbvs
