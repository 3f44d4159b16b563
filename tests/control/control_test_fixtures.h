#pragma once
// Shared by the control tests: the shipped camera mount, the paper_dekf table target, the
// shipped controller goal and excitation, all built by hand so the math tests do not depend
// on the YAML loader (controller_config_test.cpp checks the shipped files agree).

#include <cmath>

#include "control/excitation_trajectory.h"
#include "geometry/pose.h"
#include "geometry/roll_pitch_yaw.h"
#include "robot/a255_test_arm.h"
#include "robot/serial_arm.h"

namespace pbvs {
namespace test {

// config/camera.yaml's X_EC.
inline Pose ShippedX_EC() {
  return MakePose(RotationFromRpy(Vector3(Degrees(90), 0.0, 0.0)), Vector3(0.0, 0.045, 0.03));
}

// config/scenarios/paper_dekf.yaml's world X_BO.
inline Pose PaperTableX_BO() {
  return MakePose(RotationFromRpy(Vector3(Degrees(20), 0.0, 0.0)), Vector3(0.35, -0.07, 0.015));
}

// config/controller.yaml's desired X_EO.
inline Pose ShippedX_EO_desired() {
  return MakePose(RotationFromRpy(Vector3(Degrees(90), 0.0, Degrees(180))),
                  Vector3(-0.0154, 0.0132, 0.1838));
}

// config/controller.yaml's excitation (= config/excite.yaml).
inline ExcitationOptions ShippedExcitation() {
  ExcitationOptions options;
  options.motion.center_B = Vector3(0.379, -0.047, 0.27);
  options.motion.radii = Eigen::Vector2d(0.05, 0.03);
  options.motion.period = 4.0;
  options.motion.yaw = 0.0;
  options.approach_time = 3.0;
  return options;
}

// What a perfect estimator reports: X_EO(q) = X_BE(q)^-1 * X_BO.
inline Pose TrueX_EO(const SerialArm& arm, const JointVector& q, const Pose& X_BO) {
  return arm.ForwardKinematics(q).inverse(Eigen::Isometry) * X_BO;
}

}  // namespace test
}  // namespace pbvs
