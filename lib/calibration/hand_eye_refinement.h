#pragma once
// The maximum-likelihood hand-eye solution (docs/hardware.md "Hand-eye calibration"): from an
// AX = XB start (hand_eye.h), Levenberg-Marquardt over X_EC and the board's pose in the base,
// X_BO (O the board's frame, as in the samples' X_CO), minimising the reprojection error of
// every board point in every sample, each sample's flange pose X_BE known from the encoders:
//   r_ik = uv_ik - pi(X_EC^-1 X_BE_i^-1 X_BO p_O,k).
// Under independent Gaussian pixel noise on the points this is the maximum-likelihood
// estimate, and 12 unknowns are fitted to every point at once. AX = XB instead fits X_EC to
// the PnP poses X_CO_i, each solved alone from one view: their errors are large along the
// optical axis and correlated with the rotation, and AX = XB weights none of that (Tabb and
// Ahmad Yousef 2017, "Solving the robot-world hand-eye(s) calibration problem with
// iterative methods", Machine Vision and Applications 28: the reprojection cost is the
// accurate one). The covariance of X_EC is the inverse Fisher information of the points,
// sigma^2 (J^T J)^-1, with sigma estimated from the residuals: what an operator needs to
// know how good the calibration is.
//
// Both poses are perturbed on the right, X (+) delta = (R Exp(omega), p + R t),
// delta = [omega (rad); t (m)] in the pose's own child frame (C for X_EC, O for X_BO).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "camera/pinhole_camera.h"
#include "geometry/pose.h"

namespace pbvs {

using HandEyeMatrix6 = Eigen::Matrix<double, 6, 6>;
using HandEyeDelta = Eigen::Matrix<double, 6, 1>;

// One view at rest: the flange pose and the board's points in the image, in the order of
// points_O (CalibrationBoard::Points).
struct HandEyeView {
  Pose X_BE;
  std::vector<Vector2> uv_px;
};

struct HandEyeRefinementOptions {
  int max_iterations = 50;  // Levenberg-Marquardt iterations, accepted or rejected steps
  // Converged once max_i |g_i| / sqrt(H_ii) is this small (the gradient per unknown in units
  // of its information: dimensionless), ...
  double gradient_tolerance = 1e-10;
  // ... or the step, max_i |dx_i| sqrt(H_ii), is this small, ...
  double step_tolerance = 1e-12;
  // ... or an accepted step lowers the cost by less than this fraction of it.
  double cost_tolerance = 1e-15;
  // Damping of the first step, relative to diag(H) (Marquardt's scaling).
  double initial_lambda = 1e-3;
  // The pixel noise std for the covariance (px); 0 estimates it from the residuals,
  // sqrt(|r|^2 / (2N - 12)), which is what a real calibration has.
  double pixel_std = 0.0;
  // Throws std::invalid_argument "hand-eye refinement options: FIELD: expected X, received Y".
  void Validate() const;
};

struct HandEyeRefinement {
  Pose X_EC = Pose::Identity();
  Pose X_BO = Pose::Identity();
  // X_EC's covariance with X_BO marginalised out, in the flange frame E: the rotation error
  // (rad, about E's axes) then the position error (m, along E's axes), first order.
  HandEyeMatrix6 X_EC_covariance = HandEyeMatrix6::Zero();
  Vector3 angle_std = Vector3::Zero();     // rad, about E's x, y, z
  Vector3 position_std = Vector3::Zero();  // m, along E's x, y, z
  // sqrt of the trace of each block: the RMS of the error's norm (m, rad), the figure the
  // error of one calibration is of the size of.
  double position_std_norm = 0.0;
  double angle_std_norm = 0.0;
  double pixel_std = 0.0;       // px, the std the covariance was scaled with
  double rms_px = 0.0;          // px, RMS over every residual coordinate at the estimate
  double initial_rms_px = 0.0;  // ... at the start
  std::vector<double> view_rms_px;  // px, each view's RMS at the estimate, views' order
  int num_points = 0;           // points used (each two residuals)
  int iterations = 0;
  bool converged = false;
  std::string termination;      // why it stopped, readable
};

// Throws std::invalid_argument for bad input (no views, a view whose point count is not
// points_O's, a non-finite point or pose, fewer than 12 residuals, invalid options or
// intrinsics) and std::domain_error for degenerate geometry (a point behind its camera at
// the start, a singular normal matrix at the estimate). Non-convergence is in the result.
HandEyeRefinement RefineHandEye(const CameraIntrinsics& intrinsics,
                                const Eigen::Matrix3Xd& points_O,
                                const std::vector<HandEyeView>& views, const Pose& initial_X_EC,
                                const Pose& initial_X_BO,
                                const HandEyeRefinementOptions& options = {});

// The retraction above: (R Exp(omega), p + R t).
Pose PerturbHandEyePose(const Pose& X, const HandEyeDelta& delta);

// The predicted pixel of p_O in a view, and its 2 x 12 Jacobian with respect to
// [delta_EC; delta_BO] at zero (for RefineHandEye and its finite-difference test).
// Throws std::domain_error if the point is behind the camera.
Vector2 PredictHandEyePixel(const PinholeCamera& camera, const Pose& X_BE, const Pose& X_EC,
                            const Pose& X_BO, const Vector3& p_O,
                            Eigen::Matrix<double, 2, 12>* jacobian = nullptr);

}  // namespace pbvs
