#include "estimation/core/pose_reseed.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "estimation/core/base_point_measurement.h"
#include "geometry/roll_pitch_yaw.h"

namespace pbvs {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

TEST(PoseReseedTest, DistanceIsZeroForTheSamePoseAndCountsSigmasOtherwise) {
  const Pose X_EB = MakePose(RotationFromRpy(Vector3(0.3, -0.1, 2.9)), Vector3(-0.2, 0.1, 0.3));
  const Pose X_BO = MakePose(RotationFromRpy(Vector3(0.35, 0.0, 0.0)), Vector3(0.35, -0.07, 0.015));
  const PoseVector W = PoseVectorFromPose(X_EB * X_BO);
  const Matrix6 P_pose = (PoseVector() << 1e-6, 1e-6, 4e-6, 1e-4, 1e-4, 1e-4).finished().asDiagonal();
  const Matrix6 tiny = 1e-16 * Matrix6::Identity();
  EXPECT_NEAR(ComparePoseWithTargetPose(W, P_pose, X_EB, X_BO, tiny).mahalanobis_squared, 0.0,
              1e-9);
  // 3 sigma off in Z, 2 in psi: 9 + 4.
  PoseVector off = W;
  off[kPoseZ] += 3.0 * 2e-3;
  off[kPosePsi] += 2.0 * 1e-2;
  const PoseDisagreement d = ComparePoseWithTargetPose(off, P_pose, X_EB, X_BO, tiny);
  EXPECT_NEAR(d.mahalanobis_squared, 13.0, 1e-6);
  EXPECT_LT((d.W_model - W).norm(), 1e-12);
  // An angle a whole turn away is the same angle.
  PoseVector turned = W;
  turned[kPosePhi] += 2.0 * M_PI;
  EXPECT_NEAR(ComparePoseWithTargetPose(turned, P_pose, X_EB, X_BO, tiny).mahalanobis_squared,
              0.0, 1e-9);
}

TEST(PoseReseedTest, TheModelCovarianceIsCarriedIntoThePoseVector) {
  // A small perturbation delta of X_BO moves W_EO by J delta: Sigma_model = J Sigma J^T
  // predicts the spread of W_EO over perturbations drawn from Sigma.
  const Pose X_EB = MakePose(RotationFromRpy(Vector3(-0.2, 0.1, 3.0)), Vector3(0.1, 0.05, 0.28));
  const Pose X_BO = MakePose(RotationFromRpy(Vector3(1.0, 0.0, 0.0)), Vector3(0.3, 0.0, 0.015));
  Matrix6 Sigma = Matrix6::Zero();
  Sigma.diagonal() << 1e-6, 4e-6, 1e-6, 1e-8, 4e-8, 1e-8;
  const PoseDisagreement d = ComparePoseWithTargetPose(
      PoseVectorFromPose(X_EB * X_BO), Matrix6::Identity(), X_EB, X_BO, Sigma);
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  Matrix6 sample = Matrix6::Zero();
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    TargetPoseDelta delta;
    for (int i = 0; i < 6; ++i) delta[i] = std::sqrt(Sigma(i, i)) * normal(rng);
    PoseVector dW = PoseVectorFromPose(X_EB * PerturbTargetPose(X_BO, delta)) - d.W_model;
    for (int a = kPosePhi; a <= kPosePsi; ++a) dW[a] = WrapAngle(dW[a]);
    sample += dW * dW.transpose() / n;
  }
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(sample(i, i), d.Sigma_model(i, i), 0.05 * d.Sigma_model(i, i) + 1e-12) << i;
  }
}

}  // namespace
}  // namespace pbvs
