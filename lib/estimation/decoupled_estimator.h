#pragma once
// The decoupled EKF of the paper (section IV): a pose EKF at the camera rate and a target
// model EKF on view pairs (k-N, k) (every N frames as in the paper, or on a denser schedule,
// model_update_schedule.h), initialised from the rough single-view estimate (section III) or
// the midpoint estimate (section II). Only the model flows from the
// model EKF into the pose EKF; the model EKF never sees the pose EKF's estimate.

#include <Eigen/Core>
#include <deque>
#include <optional>
#include <string>

#include "camera/pinhole_camera.h"
#include "estimation/estimator_options.h"
#include "estimation/core/model_ekf.h"
#include "estimation/core/model_measurement.h"
#include "estimation/core/pose_ekf.h"
#include "estimation/core/nis_monitor.h"
#include "estimation/target_estimator.h"
#include "estimation/tracking_status.h"
#include "target/target_layout.h"

namespace pbvs {

class DecoupledEstimator final : public TargetEstimator {
 public:
  DecoupledEstimator(const PinholeCamera& camera, const TargetLayout& layout, const Pose& X_EC,
                     const EstimatorOptions& options);

  // One camera frame with the encoder-derived X_BE at its exposure time. Frames must come in
  // time order; an older frame throws std::invalid_argument and changes nothing (view_checks.h).
  // A frame that leaves the state NaN or infinite resets the estimator (reset_non_finite).
  EstimatorFrameReport ProcessFrame(const View& view) override;

  // Forgets the pose, the model and the view history: the next usable frame initialises
  // again (as after construction). Frames must still come after last_utime(), and
  // model_version() keeps counting, so that consumers see the new model as a change.
  void StartFrom(const StartEstimate& start, const View& view) override;
  void Reset() override;
  // Starts again with another hand-eye pose X_EC (a refinement from the target,
  // estimator_node/hand_eye_refiner.h) and the model, its covariance ((3p-6)^2) and the
  // target pose X_BO found with it: the model EKF from them, the pose EKF at
  // X_EO = X_BE^-1 X_BO for `view` (its rates kept), the history from `view` on. `view`
  // must not be older than the last frame. Throws std::invalid_argument for a non-rigid
  // pose, a model of the wrong size or a covariance that is not finite and symmetric.
  void RestartWithHandEye(const Pose& X_EC, const Eigen::VectorXd& beta_O,
                          const Eigen::MatrixXd& model_covariance, const Pose& X_BO,
                          const View& view);
  const Pose& X_EC() const { return X_EC_; }

  std::string name() const override { return "dekf"; }
  EstimatorStatus status() const override { return tracking_.status(); }
  bool initialized() const override { return pose_ekf_.initialized(); }
  const PoseEkf& pose_ekf() const { return pose_ekf_; }
  const ModelEkf& model_ekf() const { return model_ekf_; }
  PoseVector pose() const override { return pose_ekf_.pose(); }
  PoseVector pose_std() const override { return pose_ekf_.pose_std(); }
  Eigen::Matrix3Xd points_O() const override { return model_ekf_.points_O(); }
  Eigen::VectorXd beta_O() const override { return model_ekf_.beta_O(); }
  Eigen::MatrixXd model_covariance() const override { return model_ekf_.covariance(); }
  // The model's every coordinate std below model_converged_std, and its innovations not too
  // large for the configured pixel noise (nis_monitor).
  bool model_converged() const override;
  // "" while the model's innovations fit the configured pixel noise; else why not, for an
  // operator (NisMonitor::Describe).
  std::string consistency_warning() const;
  const NisMonitor& nis_monitor() const { return nis_monitor_; }
  // Incremented by every change of the model the pose EKF uses.
  int model_version() const { return model_version_; }
  // pose_ekf.still_*: the arm was still at the latest frame, and for how many frames in a row
  // (the pose EKF integrating them, docs/decoupled_ekf.md "A precise finish").
  bool still() const { return still_; }
  int64_t still_frames() const { return still_frames_; }
  int64_t last_utime() const { return last_utime_; }
  const TargetLayout& layout() const { return layout_; }
  const EstimatorOptions& options() const { return options_; }

 private:
  // ProcessFrame on a checked view.
  EstimatorFrameReport Step(const View& view);
  // Pose, model and their covariances all finite.
  bool Finite() const;
  void InitializeFrom(const Eigen::Matrix3Xd& points_O, const Pose& X_EO, double model_std,
                      const View& view, const PoseVector& W_EO_dot = PoseVector::Zero());
  bool TrySwitchToMidpoint(const View& view);
  // LOST: the pose from this view's features and the kept model, if they are consistent
  // (pose_from_model.h); the pose EKF restarts there, the model EKF is not touched.
  void ReacquirePose(const View& view, EstimatorFrameReport* report);
  // True if the model was updated; accept_partial: a pair that misses features may update
  // (estimate_target_pose, after the first update) what both its views hold.
  bool MaybeUpdateModel(bool accept_partial, EstimatorFrameReport* report);
  // estimate_target_pose, after a model update: the check above.
  void ReconcilePoseWithModel(const View& view, EstimatorFrameReport* report);

  PinholeCamera camera_;
  TargetLayout layout_;
  Pose X_EC_;
  EstimatorOptions options_;
  PoseEkf pose_ekf_;
  ModelEkf model_ekf_;
  NisMonitor nis_monitor_;  // of model_ekf_'s updates since its initialisation
  Eigen::Matrix3Xd model_points_O_;  // the model the pose EKF uses
  std::deque<View> history_;         // the last N + 1 views since the start
  EstimatorStart start_;
  std::optional<View> midpoint_anchor_;  // midpoint_after_rough: the rough start's view
  bool midpoint_pending_ = false;        // midpoint_after_rough: the switch is still to come
  TrackingStatus tracking_;
  bool has_frame_ = false;
  int64_t last_utime_ = 0;
  int64_t frames_since_init_ = 0;
  bool update_retry_pending_ = false;  // retry_skipped_updates: the last scheduled one failed
  int frames_retried_ = 0;             // frames since the scheduled frame while retrying
  int model_version_ = 0;
  bool still_ = false;
  int64_t still_frames_ = 0;
};

}  // namespace pbvs
