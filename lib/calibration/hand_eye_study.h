#pragma once
// How well the hand-eye solution recovers X_EC at a given pixel noise, over Monte Carlo
// trials (pbvs_hand_eye_study, docs/RESULTS.md "The hardware path"): the arm visits up to
// max_views of pbvs_calibration_poses' planned views of a chessboard; its corners are
// projected with the true X_EC and the camera's intrinsics, Gaussian pixel noise is added,
// the board's pose comes from solvePnP on them (calibration/board_pose.h) as in the real
// collector, and CalibrateHandEye solves, once per AX = XB solver on the same samples, and
// refines. The figures are the errors of the X_EC found, before and after the refinement,
// and the refinement's own std beside them (is the std it reports the error it makes?).

#include <cstdint>
#include <string>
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
  // config/camera_sim.yaml's chessboard: 9 x 6 inner corners 9 mm apart.
  CalibrationBoard board{CalibrationBoard::Kind::kChessboard, 9, 6, 0.009};
  // A view is used only if the board is found in it (BoardOutlineInView).
  double outline_squares = 0.25;
  Vector3 look_at_B = Vector3(0.35, -0.07, 0.015);  // m, the board's centre in the base
  // The board lies flat, turned by this about the base's z (deg): 20 is
  // config/camera_sim.yaml's chessboard, the scene of ctest -R calibrate_hand_eye.
  double board_yaw_deg = 20.0;
  ViewPlanOptions plan;         // the views planned (pbvs_calibration_poses' defaults)
  // The AX = XB solvers, each on the same samples of every trial (at least one).
  std::vector<HandEyeSolver> solvers = {HandEyeSolver::kVisp};
  bool refine = true;           // and each refined on the corners
  // Throws std::invalid_argument "HandEyeStudyOptions.FIELD: expected X, received Y".
  void Validate() const;
};

// Per trial that solved.
struct HandEyeStudyErrors {
  std::vector<double> position_mm;
  std::vector<double> angle_deg;
};

struct HandEyeSolverStudy {
  HandEyeSolver solver = HandEyeSolver::kVisp;
  HandEyeStudyErrors initial;  // the AX = XB X_EC against the truth
  HandEyeStudyErrors refined;  // the refined one (empty without refine)
  // The refinement's 1-sigma figures (position_std_norm, angle_std_norm) per trial.
  std::vector<double> position_std_mm, angle_std_deg;
  int failures = 0;            // trials it refused or failed
  std::string first_failure;   // what the first one said
};

struct HandEyeStudyResult {
  int views = 0;                // planned views visited per trial
  // Samples per trial: the views with the whole board in the image (and PnP solved).
  int min_samples = 0, max_samples = 0;
  double axis_spread_deg = 0.0; // of the flange's relative rotations (the last trial's)
  std::vector<HandEyeSolverStudy> solvers;  // options.solvers' order
};

HandEyeStudyResult RunHandEyeStudy(const SerialArm& arm, const CameraIntrinsics& intrinsics,
                                   const Pose& X_EC, const JointVector& q_seed,
                                   const HandEyeStudyOptions& options);

// Whether findChessboardCorners finds the board seen at X_CO (the frame of board.Points()):
// its outline, the extreme inner corners moved outline_squares squares further out, in
// the image. On the camera sim's renders the board is found down to 0.25 squares and not
// at 0.125 (tests/calibration/hand_eye_study_test.cpp): the outer squares may be cut.
bool BoardOutlineInView(const PinholeCamera& camera, const CalibrationBoard& board,
                        const Pose& X_CO, double outline_squares);

// The nearest-rank percentile q in [0, 1] of values (0 if empty): median q = 0.5.
double StudyPercentile(std::vector<double> values, double q);
// sqrt(mean(v^2)) (0 if empty).
double StudyRms(const std::vector<double>& values);

}  // namespace pbvs
