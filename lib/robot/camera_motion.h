#pragma once
// Camera placements and the paper's periodic excitation motion (section V.B: the
// end-effector moving periodically in a plane parallel to the base), turned into joint
// angles by inverse kinematics. Shared by the offline runner, the exciter and the controller.

#include <Eigen/Core>

#include "geometry/pose.h"
#include "robot/serial_arm.h"

namespace pbvs {

// A camera looking straight down (assumption a2's "normal position"), turned by `yaw` about
// the vertical: R_BC = Rz(yaw) Rx(pi). A CRS-style 5-DOF arm can tilt its optical axis only
// within its vertical arm plane, so straight down is the orientation it reaches everywhere.
struct CameraView {
  Vector3 camera_position_B = Vector3::Zero();  // m
  double yaw = 0.0;                             // rad
  Pose X_BC() const;
};

// The camera centre on an ellipse in a plane parallel to the base, looking straight down
// with a fixed yaw: at time t the phase is 2 pi t / period.
struct EllipseMotion {
  Vector3 center_B = Vector3::Zero();            // m
  Eigen::Vector2d radii = Eigen::Vector2d::Zero();  // m, along x_B and y_B
  double period = 4.0;                           // s
  double yaw = 0.0;                              // rad
  CameraView ViewAt(double t) const;
  // Throws std::invalid_argument naming the field (non-finite, period <= 0, radii < 0).
  void Validate() const;
};

// Joint angles that put the camera at `view`, starting the IK at `seed`. Throws
// std::runtime_error ("expected an exact inverse-kinematics solution, received errors ...")
// if the arm cannot reach it.
JointVector SolveCameraView(const SerialArm& arm, const Pose& X_EC, const CameraView& view,
                            const JointVector& seed);

}  // namespace pbvs
