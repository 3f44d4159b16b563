#include "estimation/core/pose_reseed.h"

#include <Eigen/Cholesky>

#include "estimation/core/base_point_measurement.h"
#include "geometry/roll_pitch_yaw.h"

namespace pbvs {
namespace {

// Step of the numerical d W_EO / d delta (rad, m).
constexpr double kPerturbationStep = 1e-7;

PoseVector Wrapped(PoseVector d) {
  for (int a = kPosePhi; a <= kPosePsi; ++a) d[a] = WrapAngle(d[a]);
  return d;
}

}  // namespace

PoseDisagreement ComparePoseWithTargetPose(const PoseVector& W_pose,
                                           const Eigen::Matrix<double, 6, 6>& P_pose,
                                           const Pose& X_EB, const Pose& X_BO,
                                           const Eigen::Matrix<double, 6, 6>& Sigma_delta) {
  PoseDisagreement result;
  result.W_model = PoseVectorFromPose(X_EB * X_BO);
  Eigen::Matrix<double, 6, 6> J;
  for (int i = 0; i < 6; ++i) {
    TargetPoseDelta delta = TargetPoseDelta::Zero();
    delta[i] = kPerturbationStep;
    J.col(i) = Wrapped(PoseVectorFromPose(X_EB * PerturbTargetPose(X_BO, delta)) -
                       result.W_model) / kPerturbationStep;
  }
  result.Sigma_model = J * Sigma_delta * J.transpose();
  const PoseVector difference = Wrapped(result.W_model - W_pose);
  result.mahalanobis_squared =
      difference.dot((P_pose + result.Sigma_model).ldlt().solve(difference));
  return result;
}

}  // namespace pbvs
