#pragma once
// Eye-in-hand calibration of X_EC (pbvs_calibrate_hand_eye, docs/hardware.md "Hand-eye
// calibration"): from samples at rest of the flange pose X_BE (encoders, forward
// kinematics), the board's pose in the camera X_CO (its image and the intrinsics) and the
// board's points in the image, with the board still in B.
// 1. X_BE_i X_EC X_CO_i = X_BO for every i, the AX = XB problem, solved by ViSP's
//    vpHandEyeCalibration (Tsai-Lenz rotation and translation, then its own refinement of
//    that pose equation) or one of OpenCV's calibrateHandEye / calibrateRobotWorldHandEye
//    solvers (HandEyeSolver).
// 2. From there, the maximum-likelihood refinement on the points' reprojection
//    (hand_eye_refinement.h), X_EC's covariance with it. It is what makes the calibration
//    good to a fraction of a millimetre at 0.5 px (docs/RESULTS.md "The hardware path").
// It refuses samples that cannot determine X_EC: too few, or relative motions whose
// rotation axes are (nearly) parallel, which leaves the translation along them free (Tsai
// and Lenz 1989). The residuals are the board's pose in B as each sample puts it, against
// their mean.

#include <optional>
#include <string>
#include <vector>

#include "calibration/calibration_board.h"
#include "calibration/camera_calibration.h"
#include "calibration/hand_eye_refinement.h"
#include "camera/pinhole_camera.h"
#include "geometry/pose.h"

namespace pbvs {

struct HandEyeSample {
  Pose X_BE;          // the flange at rest (forward kinematics of ROBOT_STATUS's joints)
  Pose X_CO;          // the board in the camera (PnP on its points)
  std::string name;   // for the report
  // The board's points in the image (px), CalibrationBoard::Points order: what the
  // refinement fits. Empty for AX = XB alone.
  std::vector<Vector2> points;
};

// The AX = XB start. OpenCV 4.6 (Debian's) predates the fix of its Tsai, Horaud and
// Daniilidis solvers (opencv/opencv#24897: near-zero relative rotations not filtered out,
// quaternion signs not matched), so each is checked against the truth by
// pbvs_hand_eye_study --solvers all (docs/RESULTS.md "The hardware path").
enum class HandEyeSolver {
  kVisp,        // vpHandEyeCalibration::calibrate (ViSP 3.5)
  kTsai,        // cv::calibrateHandEye, CALIB_HAND_EYE_TSAI
  kPark,        // ... CALIB_HAND_EYE_PARK
  kHoraud,      // ... CALIB_HAND_EYE_HORAUD
  kAndreff,     // ... CALIB_HAND_EYE_ANDREFF
  kDaniilidis,  // ... CALIB_HAND_EYE_DANIILIDIS
  kShah,        // cv::calibrateRobotWorldHandEye, CALIB_ROBOT_WORLD_HAND_EYE_SHAH (X_EC and X_BO)
  kLi,          // ... CALIB_ROBOT_WORLD_HAND_EYE_LI
};
std::vector<HandEyeSolver> AllHandEyeSolvers();
std::string HandEyeSolverName(HandEyeSolver solver);  // "visp", "tsai", ...
// Throws std::invalid_argument "--solver: expected one of visp, tsai, ..., received 'x'".
HandEyeSolver ParseHandEyeSolver(const std::string& name);

struct HandEyeOptions {
  int min_samples = 8;
  // Spread of the relative motions' rotation axes: their RMS angle from their best line
  // (deg); near 0 one translation direction is undetermined.
  double min_axis_spread_deg = 20.0;
  // Relative motions rotating less than this (deg) carry no axis and are not counted.
  double min_rotation_deg = 5.0;
  HandEyeSolver solver = HandEyeSolver::kVisp;  // the AX = XB start
  bool refine = true;  // the reprojection refinement (with the board and the intrinsics)
  HandEyeRefinementOptions refinement;
  void Validate() const;
};

struct HandEyeResult {
  Pose X_EC;           // the refined X_EC if refined, else the AX = XB one
  Pose initial_X_EC;   // the AX = XB solution
  HandEyeSolver solver = HandEyeSolver::kVisp;
  // The refinement, its covariance and reprojection residuals, if it ran.
  std::optional<HandEyeRefinement> refinement;
  // The board in B from each sample, X_BE_i X_EC X_CO_i, against their mean: each sample's
  // translation (m) and rotation (rad) residual, and their RMS.
  std::vector<double> position_residuals, angle_residuals;
  double position_rms = 0.0, angle_rms = 0.0;
  double axis_spread_deg = 0.0;  // of the relative motions used
  int rotations_used = 0;        // relative motions above min_rotation_deg
};

// AX = XB alone (options.refine is not looked at; the samples need no points).
// Throws CalibrationRefused naming what is missing (samples, rotation, axis spread), and
// std::runtime_error if the solver fails or returns a pose that is not one.
HandEyeResult CalibrateHandEye(const std::vector<HandEyeSample>& samples,
                               const HandEyeOptions& options);
// AX = XB, then, with options.refine, the reprojection refinement on every sample's points
// of `board` seen with `intrinsics`. Throws as above, std::invalid_argument for a sample
// whose point count is not the board's, and the refinement's std::domain_error.
HandEyeResult CalibrateHandEye(const std::vector<HandEyeSample>& samples,
                               const CalibrationBoard& board, const CameraIntrinsics& intrinsics,
                               const HandEyeOptions& options);

// The report: X_EC (translation, rpy_deg), its std if refined, the residuals per sample
// and the conditioning.
std::string HandEyeReport(const HandEyeResult& result, const std::vector<HandEyeSample>& samples);

// camera.yaml's text with its X_EC entry (the top-level key and its indented lines, or an
// inline mapping) replaced by X_EC (translation m, rpy_deg), commented with `note`; the rest
// of the file is kept as it is. Throws std::invalid_argument if the text has no X_EC entry.
std::string ReplaceCameraYamlXec(const std::string& camera_yaml, const Pose& X_EC,
                                 const std::string& note);

// ViSP's eMc as a pose vector file (vpPoseVector::saveYAML: tx ty tz tux tuy tuz, m and rad),
// the format ViSP's hand-eye examples read. Throws std::runtime_error on failure.
void WriteVispEmc(const Pose& X_EC, const std::string& path);

}  // namespace pbvs
