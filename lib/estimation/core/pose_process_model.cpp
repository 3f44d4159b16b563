#include "estimation/core/pose_process_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "geometry/roll_pitch_yaw.h"

namespace pbvs {

void PoseProcessNoise::Validate() const {
  for (const double value : {linear_acceleration_psd, angular_acceleration_psd}) {
    if (!std::isfinite(value) || value < 0.0) {
      std::ostringstream msg;
      msg << "pose EKF process noise: expected a finite PSD >= 0, received " << value;
      throw std::invalid_argument(msg.str());
    }
  }
}

PoseCovariance PoseTransitionMatrix(double dt) {
  PoseCovariance A = PoseCovariance::Identity();
  for (int i = 0; i < 6; ++i) A(PositionIndexOf(i), RateIndexOf(i)) = dt;
  return A;
}

PoseCovariance PoseProcessCovariance(double dt, const PoseProcessNoise& noise) {
  PoseCovariance Q = PoseCovariance::Zero();
  for (int i = 0; i < 6; ++i) {
    const double q = i < 3 ? noise.linear_acceleration_psd : noise.angular_acceleration_psd;
    const int p = PositionIndexOf(i), v = RateIndexOf(i);
    Q(p, p) = q * dt * dt * dt / 3.0;
    Q(p, v) = Q(v, p) = q * dt * dt / 2.0;
    Q(v, v) = q * dt;
  }
  return Q;
}

namespace {

// omega_space = E(rpy) * d(rpy)/dt for R = Rz(phi) Ry(theta) Rx(psi): the columns are the
// axes of the three elementary rotations, expressed in the space frame.
Matrix3 SpaceRateMap(const Vector3& rpy) {
  const Matrix3 Rz = Eigen::AngleAxisd(rpy[0], Vector3::UnitZ()).toRotationMatrix();
  const Matrix3 Ry = Eigen::AngleAxisd(rpy[1], Vector3::UnitY()).toRotationMatrix();
  Matrix3 E;
  E.col(0) = Vector3::UnitZ();
  E.col(1) = Rz * Vector3::UnitY();
  E.col(2) = Rz * Ry * Vector3::UnitX();
  return E;
}

}  // namespace

PoseState EgoMotionTransition(const PoseState& x, const Pose& X_EkEkm1, double dt,
                              PoseCovariance* F) {
  if (!std::isfinite(dt) || dt < 0.0) {
    std::ostringstream msg;
    msg << "pose EKF ego-motion prediction: expected dt >= 0 s, received " << dt;
    throw std::invalid_argument(msg.str());
  }
  const PoseVector W = PoseVectorOf(x);
  const PoseVector W_moved = PoseVectorFromPose(X_EkEkm1 * PoseFromVector(W));
  // d rpy_moved / d rpy: a change d(rpy) turns R by E(rpy) d(rpy) in the space frame;
  // R_moved = R_Delta R turns by R_Delta E(rpy) d(rpy) = E(rpy_moved) d(rpy_moved).
  const Matrix3 E_moved = SpaceRateMap(W_moved.segment<3>(kPosePhi));
  if (std::abs(E_moved.determinant()) < 1e-9) {
    throw std::domain_error(
        "pose EKF ego-motion prediction: expected theta away from +-90 deg "
        "(gimbal lock), received a pose at it");
  }
  const Matrix3 drpy = E_moved.inverse() * X_EkEkm1.linear() * SpaceRateMap(W.segment<3>(kPosePhi));
  Eigen::Matrix<double, 6, 6> F_pose = Eigen::Matrix<double, 6, 6>::Zero();
  F_pose.topLeftCorner<3, 3>() = X_EkEkm1.linear();
  F_pose.bottomRightCorner<3, 3>() = drpy;
  const PoseVector W_dot = PoseRatesOf(x);
  PoseVector W_next = W_moved + dt * W_dot;
  // Keep each angle on the branch of the previous estimate (the update wraps them later).
  for (int i = 3; i < 6; ++i) W_next[i] = W[i] + WrapAngle(W_next[i] - W[i]);
  F->setZero();
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) (*F)(PositionIndexOf(r), PositionIndexOf(c)) = F_pose(r, c);
    (*F)(PositionIndexOf(r), RateIndexOf(r)) = dt;
    (*F)(RateIndexOf(r), RateIndexOf(r)) = 1.0;
  }
  return PoseStateFrom(W_next, W_dot);
}

}  // namespace pbvs
