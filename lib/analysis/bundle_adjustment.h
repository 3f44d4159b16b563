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

#include <Eigen/Core>
#include <string>
#include <vector>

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
  double rms_px = 0.0;        // px, RMS over every residual coordinate at the estimate
  double initial_rms_px = 0.0;
  int iterations = 0;  // LM iterations spent, accepted and rejected
  bool converged = false;
  std::string termination;   // why it stopped, readable
  int num_views = 0;         // views that contributed at least one feature
  int num_measurements = 0;  // features used (each two residuals)
};

// Adjusts the model and the target pose to every view at once, starting from
// initial_points_O (3 x p in the layout's frame; the coordinates the frame fixes at zero are
// taken as zero) and initial_X_BO. Non-convergence is reported in the result, never thrown.
// A trial step that puts a point behind a camera is rejected like one that raises the cost.
// Throws std::invalid_argument for bad input (no views, a view without p positions and p
// flags, non-finite poses or points, pixel_std <= 0, fewer residuals than the 3p unknowns,
// invalid options) and std::domain_error for degenerate geometry (a point behind a camera at
// the start, a singular normal matrix at the estimate).
BundleAdjustmentResult AdjustBundle(const PinholeCamera& camera, const TargetLayout& layout,
                                    const Pose& X_EC, const std::vector<View>& views,
                                    const Eigen::Matrix3Xd& initial_points_O,
                                    const Pose& initial_X_BO, double pixel_std,
                                    const BundleAdjustmentOptions& options = {});

// The start pose in the base from an estimate X_EO made in the end-effector frame of
// start_view (estimation/init/estimator_start.h): X_BO = X_BE * X_EO.
Pose InitialTargetPose(const View& start_view, const Pose& X_EO);

}  // namespace pbvs
