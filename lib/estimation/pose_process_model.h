#pragma once
// Constant-velocity process model of the pose EKF (paper section IV): A2 is block diagonal
// with blocks [1 T; 0 1]. The process noise is white acceleration with power spectral
// density q per pose component, giving blocks q [T^3/3 T^2/2; T^2/2 T].

#include "estimation/pose_state.h"

namespace pbvs {

struct PoseProcessNoise {
  double linear_acceleration_psd = 0.05;   // (m/s^2)^2 / Hz, each of X, Y, Z
  double angular_acceleration_psd = 0.5;   // (rad/s^2)^2 / Hz, each of phi, theta, psi
  void Validate() const;
};

PoseCovariance PoseTransitionMatrix(double dt);  // A2
PoseCovariance PoseProcessCovariance(double dt, const PoseProcessNoise& noise);  // Q

}  // namespace pbvs
