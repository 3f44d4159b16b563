#pragma once
// State of the pose EKF (paper section IV): x = [X Xdot Y Ydot Z Zdot phi phidot theta
// thetadot psi psidot], the pose W_EO = [X Y Z phi theta psi] of the target in the
// end-effector frame and its rates.

#include <Eigen/Core>

#include "geometry/pose.h"

namespace pbvs {

constexpr int kPoseStateSize = 12;
using PoseState = Eigen::Matrix<double, kPoseStateSize, 1>;
using PoseCovariance = Eigen::Matrix<double, kPoseStateSize, kPoseStateSize>;

enum PoseStateIndex : int {
  kX = 0, kXDot = 1, kY = 2, kYDot = 3, kZ = 4, kZDot = 5,
  kPhi = 6, kPhiDot = 7, kTheta = 8, kThetaDot = 9, kPsi = 10, kPsiDot = 11,
};

// State index of pose-vector component i (PoseVectorIndex) and of its rate.
constexpr int PositionIndexOf(int pose_component) { return 2 * pose_component; }
constexpr int RateIndexOf(int pose_component) { return 2 * pose_component + 1; }

inline PoseVector PoseVectorOf(const PoseState& x) {
  PoseVector W;
  for (int i = 0; i < 6; ++i) W[i] = x[PositionIndexOf(i)];
  return W;
}
inline PoseVector PoseRatesOf(const PoseState& x) {
  PoseVector W_dot;
  for (int i = 0; i < 6; ++i) W_dot[i] = x[RateIndexOf(i)];
  return W_dot;
}
inline PoseState PoseStateFrom(const PoseVector& W, const PoseVector& W_dot) {
  PoseState x;
  for (int i = 0; i < 6; ++i) {
    x[PositionIndexOf(i)] = W[i];
    x[RateIndexOf(i)] = W_dot[i];
  }
  return x;
}

}  // namespace pbvs
