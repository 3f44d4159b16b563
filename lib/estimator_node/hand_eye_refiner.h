#pragma once
// The hand-eye pose X_EC refined online from the servo target (docs/decoupled_ekf.md,
// "Hand-eye refined online"). The target is static in B and the encoders give every view's
// X_BE, so the views the loop makes anyway (the excitation, the approach) are a hand-eye
// calibration with the object's own points as the pattern: the bundle adjustment of
// analysis/bundle_adjustment.h with X_EC free estimates the model, X_BO and X_EC together,
// and its covariance says when X_EC is known well enough to replace camera.yaml's.
//
// A logic class free of LCM and the clock: the estimator node offers it every processed view
// and asks it, on image time, whether a refinement is due.
//   - Views are kept one per view_interval_s of image time, and only once the flange has
//     moved min_view_translation or turned min_view_rotation from the last kept one: what
//     X_EC is observed from is the spread of the motion, and the still arm at the goal
//     would otherwise fill the set with one view. At most max_views are kept; when full,
//     every second one is dropped and the interval doubled, so the kept views always span the
//     whole motion evenly.
//   - Every refine_interval_s, with at least min_views views, the adjustment runs from the
//     estimator's current model, target pose and X_EC, with a weak prior on X_EC around
//     camera.yaml's (prior_*_std: what a calibration is expected to be within), which holds
//     the gauges an excitation may leave open without biasing what the views observe.
//   - The std is the adjustment's covariance at the noise the residuals themselves show, the
//     a-posteriori sigma = rms sqrt(2M / (2M - m)) of M features and m unknowns (thousands of
//     residuals for 21 unknowns: a precise estimate), not at the configured pixel_std, which
//     is a tracker's worst case: a camera better than that calibrates sooner.
//   - ... and with every view's flange pose known only as well as the encoders give it: the
//     adjustment takes X_BE as exact, but each view's X_BE carries the encoders' error
//     (flange_pose_covariance, from the caller: quantisation through the arm's Jacobian),
//     common to all of that view's points. The covariance reported is therefore
//     (sum_k J_k^T C_k^-1 J_k + prior)^-1 with C_k = sigma^2 I + G_k Sigma_k G_k^T per view
//     (G_k = d(pixels)/d(flange pose)), sigma the pixel part of the fit's noise: a view's 2n
//     residuals are not 2n independent measurements of X_EC when a pose error moves them
//     together.
//   - Trusted when the adjustment converged, the views observe every unknown, every axis of
//     X_EC's std is within trusted_translation_std / trusted_rotation_std, and the residuals
//     fit the pixel noise (rms at most max_rms_ratio * pixel_std; larger means something else
//     is wrong: intrinsics, tracking, a moving target). The message says which test failed.
//     The trusted figures are the accuracy the finish needs: an X_EC error enters the pose
//     X_EO = X_EC X_CO, and so the final error, one to one.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/hand_eye_bound.h"
#include "camera/pinhole_camera.h"
#include "estimation/core/view.h"
#include "geometry/pose.h"
#include "target/target_layout.h"

namespace pbvs {

struct BundleAdjustmentResult;

struct HandEyeRefinerOptions {
  bool enabled = false;
  double view_interval_s = 0.1;     // s of image time between kept views, > 0
  double min_view_translation = 0.001;  // m, flange motion since the last kept view, >= 0
  double min_view_rotation = 0.0035;    // rad (0.2 deg), or this much turn, >= 0
  int max_views = 240;              // >= min_views
  int min_views = 30;               // >= 2
  double refine_interval_s = 1.0;   // s of image time between adjustments, > 0
  int max_iterations = 30;          // Levenberg-Marquardt iterations per adjustment, >= 1
  double prior_translation_std = 0.02;  // m, per axis, > 0
  double prior_rotation_std = 0.17;     // rad (~10 deg), per axis, > 0
  double trusted_translation_std = 1e-4;  // m, every axis of C, > 0
  double trusted_rotation_std = 5e-4;     // rad (0.029 deg), every axis, > 0
  double max_rms_ratio = 1.5;             // rms_px / pixel_std, >= 1
  // Throws std::invalid_argument "hand_eye.FIELD: expected X, received Y".
  void Validate() const;
};

struct TargetHandEyeRefinement {
  int64_t utime = 0;             // image time of the newest view used
  Pose X_EC = Pose::Identity();  // the adjustment's X_EC
  Vector3 translation_std = Vector3::Zero();  // m, along x_C, y_C, z_C (NaN: unobserved)
  Vector3 rotation_std = Vector3::Zero();     // rad, about them
  Eigen::Matrix3Xd points_O;     // the adjustment's model (3 x p)
  Eigen::VectorXd beta_O;        // its free coordinates
  Eigen::MatrixXd model_covariance;  // (3p - 6)^2, X_EC marginalised out (empty: unobserved)
  Pose X_BO = Pose::Identity();  // the adjustment's target pose in B
  double rms_px = 0.0;
  int num_views = 0;
  bool trusted = false;
  std::string message;  // what was found, and why it is (not) trusted
};

class HandEyeRefiner {
 public:
  // X_EC_config is camera.yaml's (the prior's centre). Throws std::invalid_argument for
  // invalid options, a pixel_std <= 0 or a non-rigid X_EC_config.
  HandEyeRefiner(const PinholeCamera& camera, const TargetLayout& layout, const Pose& X_EC_config,
                 double pixel_std, const HandEyeRefinerOptions& options);

  // A processed view (image time order; older views are ignored) and the covariance of its
  // flange pose's error (6 x 6 over the perturbation X_BE exp(delta), delta = [omega (rad);
  // t (m)] in E; zero: exact).
  void AddView(const View& view, const Matrix6& flange_pose_covariance = Matrix6::Zero());
  // Forgets every view (the estimator restarted on another target, or after a long loss).
  void Clear();
  // Runs the adjustment if one is due at image time utime and there are enough views, from
  // the estimate given (the model, the target in B, the X_EC in use). Never throws for the
  // views' geometry: a failed adjustment is a refinement with trusted = false and its reason.
  std::optional<TargetHandEyeRefinement> MaybeRefine(int64_t utime, const Eigen::Matrix3Xd& points_O,
                                               const Pose& X_BO, const Pose& X_EC);

  int num_views() const { return static_cast<int>(views_.size()); }
  const HandEyeRefinerOptions& options() const { return options_; }

 private:
  // X_EC's 6 x 6 covariance ([omega; t] in C) at the adjustment's estimate with every view's
  // flange pose noise in its residuals' covariance (see the top); nothing if not full rank.
  std::optional<Matrix6> CovarianceWithPoseNoise(const BundleAdjustmentResult& result,
                                                 double fit_sigma,
                                                 const HandEyePrior& prior) const;

  PinholeCamera camera_;
  TargetLayout layout_;
  Pose X_EC_config_;
  double pixel_std_;
  HandEyeRefinerOptions options_;
  std::vector<View> views_;
  std::vector<Matrix6> view_covariances_;  // flange_pose_covariance per kept view
  double interval_s_;            // the current spacing (doubles as views are thinned)
  int64_t last_kept_utime_ = 0;
  int64_t last_refine_utime_ = 0;
};

}  // namespace pbvs
