#pragma once
// Shared fixtures for the estimation tests: the paper's 5-point target (section V), the test
// camera and hand-eye calibration, random poses.

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "camera/pinhole_camera.h"
#include "geometry/pose.h"
#include "geometry/roll_pitch_yaw.h"
#include "target/target_layout.h"

namespace pbvs {
namespace test {

// Labels 1..5 in model order; origin 5, axis 1, plane 4 (paper Fig. 2).
inline TargetLayout PaperLayout() { return TargetLayout({1, 2, 3, 4, 5}, 5, 1, 4); }

// The "ideal" target coordinates of section V in O (m), 3 x 5 in label order 1..5.
inline Eigen::Matrix3Xd PaperPointsO() {
  Eigen::Matrix3Xd points(3, 5);
  points.col(0) << 0.06334, 0.0, 0.0;
  points.col(1) << 0.06017, 0.015, -0.01171;
  points.col(2) << 0.03259, -0.00206, 0.03084;
  points.col(3) << 0.02508, 0.03757, 0.0;
  points.col(4) << 0.0, 0.0, 0.0;
  return points;
}

// beta_O of eq. (15): X1; X2 Y2 Z2; X3 Y3 Z3; X4 Y4.
inline Eigen::VectorXd PaperModelVector() {
  Eigen::VectorXd beta(9);
  beta << 0.06334, 0.06017, 0.015, -0.01171, 0.03259, -0.00206, 0.03084, 0.02508, 0.03757;
  return beta;
}

// The paper's points flattened onto the plane Z_O = 0 (the rough method's assumption a1).
inline Eigen::Matrix3Xd PlanarPaperPointsO() {
  Eigen::Matrix3Xd points = PaperPointsO();
  points.row(2).setZero();
  return points;
}

// 640 x 480, px = py = 800, principal point at the centre.
inline CameraIntrinsics TestIntrinsics() {
  CameraIntrinsics intrinsics;
  intrinsics.px = 800.0;
  intrinsics.py = 800.0;
  intrinsics.u0 = 320.0;
  intrinsics.v0 = 240.0;
  intrinsics.width = 640;
  intrinsics.height = 480;
  return intrinsics;
}
inline PinholeCamera TestCamera() { return PinholeCamera(TestIntrinsics()); }

// Camera in the end-effector frame: p_EC = (0, 0.045, 0.03) m, rpy (0, 0, pi/2).
inline Pose TestX_EC() {
  return MakePose(RotationFromRpy(Vector3(0.0, 0.0, M_PI / 2.0)), Vector3(0.0, 0.045, 0.03));
}

inline Matrix3 RandomRotation(std::mt19937* rng) {
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::uniform_real_distribution<double> pitch(-M_PI / 2.0, M_PI / 2.0);
  return RotationFromRpy(Vector3(angle(*rng), pitch(*rng), angle(*rng)));
}

inline Pose RandomPose(std::mt19937* rng, double max_translation = 1.0) {
  std::uniform_real_distribution<double> offset(-max_translation, max_translation);
  return MakePose(RandomRotation(rng), Vector3(offset(*rng), offset(*rng), offset(*rng)));
}

// Pixels of points_O seen by `camera` at X_CO (2 x p); all flagged found.
inline Eigen::Matrix2Xd ProjectPoints(const PinholeCamera& camera, const Pose& X_CO,
                                      const Eigen::Matrix3Xd& points_O) {
  Eigen::Matrix2Xd uv(2, points_O.cols());
  for (int j = 0; j < points_O.cols(); ++j) uv.col(j) = camera.Project(X_CO * points_O.col(j));
  return uv;
}

inline std::vector<bool> AllFound(int p) { return std::vector<bool>(p, true); }

}  // namespace test
}  // namespace pbvs
