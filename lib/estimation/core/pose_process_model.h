#pragma once
// Constant-velocity process model of the pose EKF (paper section IV): A2 is block diagonal
// with blocks [1 T; 0 1]. The process noise is white acceleration with power spectral
// density q per pose component, giving blocks q [T^3/3 T^2/2; T^2/2 T].

#include "estimation/core/pose_state.h"

namespace pbvs {

struct PoseProcessNoise {
  double linear_acceleration_psd = 0.05;   // (m/s^2)^2 / Hz, each of X, Y, Z
  double angular_acceleration_psd = 0.5;   // (rad/s^2)^2 / Hz, each of phi, theta, psi
  void Validate() const;
};

PoseCovariance PoseTransitionMatrix(double dt);  // A2
PoseCovariance PoseProcessCovariance(double dt, const PoseProcessNoise& noise);  // Q

// Ego-motion-aided prediction (not in the paper): the target is stationary, so the relative
// pose moves by the end-effector's own motion, which the encoders measure:
//   X_{E_k}O = X_{E_k E_{k-1}} X_{E_{k-1}}O,   X_{E_k E_{k-1}} = X_BE_k^-1 X_BE_{k-1}.
// The rates keep the constant-velocity model for what remains (calibration and encoder
// errors): W_k = f(W_{k-1}) + dt * Wdot_{k-1}, Wdot_k = Wdot_{k-1}. Returns the predicted
// state and writes the transition Jacobian F = dx_k/dx_{k-1} (rpy part via the space-frame
// angular-rate map of R = Rz Ry Rx). Throws std::domain_error at gimbal lock (theta = +-pi/2).
PoseState EgoMotionTransition(const PoseState& x, const Pose& X_EkEkm1, double dt,
                              PoseCovariance* F);

}  // namespace pbvs
