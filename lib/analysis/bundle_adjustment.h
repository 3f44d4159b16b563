#pragma once
// Batch bundle adjustment: the offline gold standard the online estimators are judged by.
// Levenberg-Marquardt over the target model beta_O (3p - 6) and the target pose X_BO (6),
// with every camera pose known from the encoders, X_BC = X_BE * X_EC, and every found,
// finite feature of every view contributing its two pixel residuals weighted by
// 1 / pixel_std^2. Under independent Gaussian pixel noise this is the maximum-likelihood
// estimate of beta_O, so its covariance approaches the Cramér-Rao bound
// (analysis/cramer_rao.h) as the views grow; the unknowns and their parametrisation are the
// bound's, so model_covariance and ModelCramerRaoBound(...).model_covariance compare
// directly.
//
// With estimate_hand_eye the camera's pose on the flange X_EC is estimated too (21 unknowns
// for 5 points, ordered and perturbed as in analysis/hand_eye_bound.h), for refining the
// hand-eye calibration online from the servo target (docs/decoupled_ekf.md, "Hand-eye
// observability"). Whether the views observe it depends on the excitation: a singular
// information is then reported (information_rank, null_directions), not thrown, so an online
// caller can keep collecting views; hand_eye_prior (X_EC's config value with a std per axis)
// holds the gauges the motion leaves open.

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "analysis/hand_eye_bound.h"
#include "camera/pinhole_camera.h"
#include "estimation/core/model_measurement.h"
#include "geometry/pose.h"
#include "target/target_layout.h"

namespace pbvs {

struct BundleAdjustmentOptions {
  int max_iterations = 50;  // Levenberg-Marquardt iterations (accepted or rejected steps)
  // Converged once every unknown's gradient is this small relative to its information,
  // max_i |g_i| / sqrt(H_ii) (dimensionless: whitened pixel residual per unknown).
  double gradient_tolerance = 1e-10;
  // ...or the step is this small relative to each unknown's conditional std,
  // max_i |dx_i| * sqrt(H_ii) (dimensionless),
  double step_tolerance = 1e-10;
  // ...or an accepted step, or the undamped Gauss-Newton step by its prediction, lowers the
  // cost by less than this fraction of it.
  double cost_tolerance = 1e-12;
  // Damping of the first step, relative to diag(H) (Marquardt scaling).
  double initial_lambda = 1e-3;
  // Estimate X_EC as well, from the X_EC passed as the start (see the top of this file).
  bool estimate_hand_eye = false;
  // Only with estimate_hand_eye: a Gaussian prior on X_EC, its residual weighted beside the
  // pixels' (HandEyePrior; an axis with an infinite std stays free). Without it the model's
  // scale and X_EC's axial translation are one gauge under a cone at constant distance.
  std::optional<HandEyePrior> hand_eye_prior;
  // Only with estimate_hand_eye: the relative eigenvalue of the scaled information below which
  // a direction counts as unobserved (AnalyseInformation), in (0, 1).
  double rank_tolerance = kDefaultRankTolerance;
  // Throws std::invalid_argument naming the field, what was expected and what was received.
  void Validate() const;
};

struct BundleAdjustmentResult {
  Eigen::VectorXd beta_O;     // m, the estimated model (3p - 6, eq. 15 order)
  Eigen::Matrix3Xd points_O;  // m, the same model as p points in O (3 x p, layout order)
  Pose X_BO = Pose::Identity();
  // m^2, the (3p - 6) x (3p - 6) beta_O block of pixel_std^2 (J^T J)^-1 at the estimate:
  // the model's covariance with the pose marginalised out.
  Eigen::MatrixXd model_covariance;
  Eigen::VectorXd model_std;  // m, sqrt of its diagonal
  // The camera on the flange: estimated with estimate_hand_eye, else the X_EC given.
  Pose X_EC = Pose::Identity();
  // With estimate_hand_eye and full rank (else NaN): X_EC's 6 x 6 block of pixel_std^2
  // (J^T J)^-1 (the prior's information included), over delta_EC = [omega (rad); t (m)] in C,
  // and the std of its translation (m, along x_C, y_C, z_C) and rotation (rad, about them).
  Matrix6 X_EC_covariance = Matrix6::Constant(std::numeric_limits<double>::quiet_NaN());
  Vector3 X_EC_translation_std = Vector3::Constant(std::numeric_limits<double>::quiet_NaN());
  Vector3 X_EC_rotation_std = Vector3::Constant(std::numeric_limits<double>::quiet_NaN());
  // The unknowns (3p - 6 + 6, + 6 with estimate_hand_eye) and the rank of the information at
  // the estimate. Below full rank (estimate_hand_eye only; the model-only call throws instead)
  // model_covariance and model_std are empty, the X_EC figures NaN, and null_directions says
  // which combinations the views leave open (analysis/hand_eye_bound.h NullDirection).
  int num_unknowns = 0;
  int information_rank = 0;
  bool observable() const { return information_rank == num_unknowns; }
  std::vector<NullDirection> null_directions;
  double rms_px = 0.0;        // px, RMS over every pixel residual coordinate at the estimate
  double initial_rms_px = 0.0;
  int iterations = 0;  // LM iterations spent, accepted and rejected
  bool converged = false;
  std::string termination;   // why it stopped, readable
  int num_views = 0;         // views that contributed at least one feature
  int num_measurements = 0;  // features used (each two residuals)
};

// Adjusts the model and the target pose (and with estimate_hand_eye X_EC) to every view at
// once, starting from initial_points_O (3 x p in the layout's frame; the coordinates the frame
// fixes at zero are taken as zero), initial_X_BO and X_EC. Non-convergence is reported in the
// result, never thrown. A trial step that puts a point behind a camera is rejected like one
// that raises the cost. Throws std::invalid_argument for bad input (no views, a view without
// p positions and p flags, non-finite poses or points, pixel_std <= 0, fewer residuals than
// the unknowns, the prior's axes counted as residuals, invalid options) and
// std::domain_error for degenerate geometry (a point behind a camera at the start; for the
// model-only call, a singular normal matrix at the estimate).
BundleAdjustmentResult AdjustBundle(const PinholeCamera& camera, const TargetLayout& layout,
                                    const Pose& X_EC, const std::vector<View>& views,
                                    const Eigen::Matrix3Xd& initial_points_O,
                                    const Pose& initial_X_BO, double pixel_std,
                                    const BundleAdjustmentOptions& options = {});

// The start pose in the base from an estimate X_EO made in the end-effector frame of
// start_view (estimation/init/estimator_start.h): X_BO = X_BE * X_EO.
Pose InitialTargetPose(const View& start_view, const Pose& X_EO);

}  // namespace pbvs
