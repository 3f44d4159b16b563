#pragma once
// How well the hand-eye solution recovers X_EC at a given pixel noise, over Monte Carlo
// trials (pbvs_hand_eye_study, docs/RESULTS.md "The hardware path"): the arm visits up to
// max_views of pbvs_calibration_poses' planned views of a chessboard; its corners are
// projected with the true X_EC and the camera's intrinsics, Gaussian pixel noise is added,
// the board's pose comes from solvePnP on them (calibration/board_pose.h) as in the real
// collector, and CalibrateHandEye solves. The figure is the error of the X_EC found.

#include <cstdint>
#include <vector>

#include "calibration/calibration_board.h"
#include "calibration/hand_eye.h"
#include "calibration/view_planner.h"
#include "camera/pinhole_camera.h"
#include "geometry/pose.h"
#include "robot/serial_arm.h"

namespace pbvs {

struct HandEyeStudyOptions {
  double pixel_noise_px = 0.5;  // std of each corner coordinate (>= 0)
  int trials = 100;             // >= 1
  int max_views = 15;           // views used, spread evenly over the planned ones (>= 3)
  uint64_t seed = 1;
  CalibrationBoard board;       // default 9x6 corners; set the spacing
  Vector3 look_at_B = Vector3(0.35, -0.07, 0.015);  // m, the board's centre in the base
  ViewPlanOptions plan;         // the views planned (pbvs_calibration_poses' defaults)
  void Validate() const;
};

struct HandEyeStudyResult {
  int views = 0;                          // used per trial
  std::vector<double> position_error_mm;  // per trial that solved
  std::vector<double> angle_error_deg;
  int failures = 0;                       // trials the solver refused
};

HandEyeStudyResult RunHandEyeStudy(const SerialArm& arm, const CameraIntrinsics& intrinsics,
                                   const Pose& X_EC, const JointVector& q_seed,
                                   const HandEyeStudyOptions& options);

}  // namespace pbvs
