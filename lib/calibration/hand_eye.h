#pragma once
// Eye-in-hand calibration of X_EC (pbvs_calibrate_hand_eye, docs/hardware.md "Hand-eye
// calibration"): from samples at rest of the flange pose X_BE (encoders, forward
// kinematics) and the board's pose in the camera X_CO (its image and the intrinsics), with
// the board still in B: X_BE_i X_EC X_CO_i = X_BO for every i, the AX = XB problem solved by
// ViSP's vpHandEyeCalibration (Tsai-Lenz rotation and translation, then a joint refinement).
// It refuses samples that cannot determine X_EC: too few, or relative motions whose
// rotation axes are (nearly) parallel, which leaves the translation along them free (Tsai
// and Lenz 1989). The residuals are the board's pose in B as each sample puts it, against
// their mean.

#include <string>
#include <vector>

#include "calibration/camera_calibration.h"
#include "geometry/pose.h"

namespace pbvs {

struct HandEyeSample {
  Pose X_BE;          // the flange at rest (forward kinematics of ROBOT_STATUS's joints)
  Pose X_CO;          // the board in the camera (PnP on its points)
  std::string name;   // for the report
};

struct HandEyeOptions {
  int min_samples = 8;
  // Spread of the relative motions' rotation axes: their RMS angle from their best line
  // (deg); near 0 one translation direction is undetermined.
  double min_axis_spread_deg = 20.0;
  // Relative motions rotating less than this (deg) carry no axis and are not counted.
  double min_rotation_deg = 5.0;
  void Validate() const;
};

struct HandEyeResult {
  Pose X_EC;
  // The board in B from each sample, X_BE_i X_EC X_CO_i, against their mean: each sample's
  // translation (m) and rotation (rad) residual, and their RMS.
  std::vector<double> position_residuals, angle_residuals;
  double position_rms = 0.0, angle_rms = 0.0;
  double axis_spread_deg = 0.0;  // of the relative motions used
  int rotations_used = 0;        // relative motions above min_rotation_deg
};

// Throws CalibrationRefused naming what is missing (samples, rotation, axis spread), and
// std::runtime_error if ViSP's solver fails.
HandEyeResult CalibrateHandEye(const std::vector<HandEyeSample>& samples,
                               const HandEyeOptions& options);

// The report: X_EC (translation, rpy_deg), the residuals per sample and the conditioning.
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
