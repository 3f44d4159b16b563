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
#include "estimation/estimator_start.h"
#include "estimation/model_ekf.h"
#include "estimation/model_measurement.h"
#include "estimation/model_update_schedule.h"
#include "estimation/pose_ekf.h"
#include "estimation/rough_estimator.h"
#include "estimation/nis_monitor.h"
#include "estimation/target_estimator.h"
#include "estimation/tracking_status.h"
#include "target/target_layout.h"

namespace pbvs {

struct DecoupledEstimatorOptions {
  InitializationMethod initialization = InitializationMethod::kRough;
  double target_plane_height = 0.0;  // m, z_B of the plane the rough method assumes (a1)
  RoughEstimatorOptions rough;
  PoseEkfOptions pose_ekf;
  ModelEkfOptions model_ekf;
  int model_update_interval = 60;             // N: the paper's 60 samples at 30 Hz
  // Which view pairs the model EKF updates on (model_update_schedule.h): the paper's one
  // every N frames, or one every frame, or every view in exactly one pair.
  ModelUpdatePairs model_update_pairs = ModelUpdatePairs::kPaper;
  // kEveryFrame: each view enters two pairs, so R_k is multiplied by this (>= 1) to allow
  // for the correlation the filter does not model (docs/decoupled_ekf.md).
  double overlapping_pairs_noise_scale = 2.0;
  // kPaper: a scheduled update whose pair is skipped (a feature out of view, too little
  // parallax) is tried again on the next frames' pairs (k'-N, k') until one succeeds or the
  // next scheduled frame comes. Off: the paper, which then waits N frames; with a periodic
  // motion of period 2N that can be the same unusable pair forever (docs/RESULTS.md). With
  // model_ekf.estimate_target_pose a pair missing some features may update the rest, but a
  // retried one waits up to N/2 frames for a pair with every feature first.
  bool retry_skipped_updates = true;
  double min_parallax_deg = 2.0;              // skip model updates on pairs below this
  double init_min_parallax_deg = 5.0;         // midpoint initialisation waits for this
  double rough_initial_model_std = 0.02;      // m, prior std of each coordinate after rough
  double midpoint_initial_model_std = 0.003;  // m, after midpoint
  double model_converged_std = 0.0005;        // m, largest coordinate std called converged
  // s without an update before LOST; a LOST estimate re-acquires its pose with the kept
  // model on the first frame that shows at least 4 features consistent with it.
  double lost_timeout = 0.5;
  // After a rough start (initialization = kRough), re-initialise the model and the pose from
  // the midpoint estimate (section II, eq. 3-9) on the first later view whose rays make at
  // least init_min_parallax_deg with the rough start's view. Off: the model EKF alone refines
  // the rough model (the paper's section V.B).
  bool midpoint_after_rough = false;
  // Withholds `converged` while the model updates' innovations are larger than the
  // configured pixel noise explains (nis_monitor.h).
  NisMonitorOptions nis_monitor;
  void Validate() const;
};

// The initialisation part of the options, for EstimatorStart.
StartOptions StartOptionsOf(const DecoupledEstimatorOptions& options);

class DecoupledEstimator final : public TargetEstimator {
 public:
  DecoupledEstimator(const PinholeCamera& camera, const TargetLayout& layout, const Pose& X_EC,
                     const DecoupledEstimatorOptions& options);

  // One camera frame with the encoder-derived X_BE at its exposure time. Frames must come in
  // time order; an older frame throws std::invalid_argument and changes nothing.
  EstimatorFrameReport ProcessFrame(const View& view) override;

  // Forgets the pose, the model and the view history: the next usable frame initialises
  // again (as after construction). Frames must still come after last_utime(), and
  // model_version() keeps counting, so that consumers see the new model as a change.
  void StartFrom(const StartEstimate& start, const View& view) override;
  void Reset() override;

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
  int64_t last_utime() const { return last_utime_; }
  const TargetLayout& layout() const { return layout_; }
  const DecoupledEstimatorOptions& options() const { return options_; }

 private:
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
  DecoupledEstimatorOptions options_;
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
};

}  // namespace pbvs
