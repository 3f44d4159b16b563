#pragma once
// The decoupled EKF of the paper (section IV): a pose EKF at the camera rate and a target
// model EKF every N frames on the view pair (k-N, k), initialised from the rough single-view
// estimate (section III) or the midpoint estimate (section II). Only the model flows from the
// model EKF into the pose EKF; the model EKF never sees the pose EKF's estimate.

#include <deque>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "camera/pinhole_camera.h"
#include "estimation/model_ekf.h"
#include "estimation/model_measurement.h"
#include "estimation/pose_ekf.h"
#include "estimation/rough_estimator.h"
#include "target/target_layout.h"

namespace pbvs {

enum class EstimatorStatus { kInitialising = 0, kTracking = 1, kLost = 2 };
const char* ToString(EstimatorStatus status);

enum class InitializationMethod { kRough, kMidpoint };

struct DecoupledEstimatorOptions {
  InitializationMethod initialization = InitializationMethod::kRough;
  double target_plane_height = 0.0;  // m, z_B of the plane the rough method assumes (a1)
  RoughEstimatorOptions rough;
  PoseEkfOptions pose_ekf;
  ModelEkfOptions model_ekf;
  int model_update_interval = 60;          // N: the paper's 60 samples at 30 Hz
  double min_parallax_deg = 2.0;           // skip model updates on pairs below this
  double init_min_parallax_deg = 5.0;      // midpoint initialisation waits for this
  double rough_initial_model_std = 0.02;   // m, prior std of each coordinate after rough
  double midpoint_initial_model_std = 0.003;  // m, after midpoint
  double model_converged_std = 0.0005;     // m, largest coordinate std called converged
  double lost_timeout = 0.5;               // s without an update before LOST
  // After a rough start (initialization = kRough), re-initialise the model and the pose from
  // the midpoint estimate (section II, eq. 3-9) on the first later view whose rays make at
  // least init_min_parallax_deg with the rough start's view. Off: the model EKF alone refines
  // the rough model (the paper's section V.B).
  bool midpoint_after_rough = false;
  void Validate() const;
};

// What happened in the last ProcessFrame call.
struct EstimatorFrameReport {
  bool initialized_now = false;
  bool pose_updated = false;
  int num_features_used = 0;
  int num_features_gated = 0;
  bool gate_overridden = false;  // the pose EKF's gate rejected most features: all used
  bool switched_to_midpoint = false;  // midpoint_after_rough replaced the rough start
  bool model_update_attempted = false;
  bool model_updated = false;
  std::string model_skip_reason;   // when attempted but not updated
  ModelUpdateResult model_update;
};

class DecoupledEstimator {
 public:
  DecoupledEstimator(const PinholeCamera& camera, const TargetLayout& layout, const Pose& X_EC,
                     const DecoupledEstimatorOptions& options);

  // One camera frame with the encoder-derived X_BE at its exposure time. Frames must come in
  // time order; an older frame throws std::invalid_argument and changes nothing.
  EstimatorFrameReport ProcessFrame(const View& view);

  // Forgets the pose, the model and the view history: the next usable frame initialises
  // again (as after construction). Frames must still come after last_utime(), and
  // model_version() keeps counting, so that consumers see the new model as a change.
  void Reset();

  EstimatorStatus status() const { return status_; }
  bool initialized() const { return pose_ekf_.initialized(); }
  const PoseEkf& pose_ekf() const { return pose_ekf_; }
  const ModelEkf& model_ekf() const { return model_ekf_; }
  Pose X_EO() const { return pose_ekf_.X_EO(); }
  Eigen::Matrix3Xd points_O() const { return model_ekf_.points_O(); }
  bool model_converged() const;
  // Incremented by every change of the model the pose EKF uses.
  int model_version() const { return model_version_; }
  int64_t last_utime() const { return last_utime_; }
  const TargetLayout& layout() const { return layout_; }
  const DecoupledEstimatorOptions& options() const { return options_; }

 private:
  bool TryInitialize(const View& view, EstimatorFrameReport* report);
  void InitializeFrom(const Eigen::Matrix3Xd& points_O, const Pose& X_EO, double model_std,
                      const View& view, const PoseVector& W_EO_dot = PoseVector::Zero());
  bool TrySwitchToMidpoint(const View& view);
  void MaybeUpdateModel(EstimatorFrameReport* report);

  PinholeCamera camera_;
  TargetLayout layout_;
  Pose X_EC_;
  DecoupledEstimatorOptions options_;
  PoseEkf pose_ekf_;
  ModelEkf model_ekf_;
  Eigen::Matrix3Xd model_points_O_;  // the model the pose EKF uses
  std::deque<View> history_;         // the last N + 1 views
  std::optional<View> midpoint_anchor_;  // first view of the midpoint pair
  bool midpoint_pending_ = false;        // midpoint_after_rough: the switch is still to come
  EstimatorStatus status_ = EstimatorStatus::kInitialising;
  bool has_frame_ = false;
  int64_t last_utime_ = 0;
  int64_t last_pose_update_utime_ = 0;
  int64_t frames_since_init_ = 0;
  int model_version_ = 0;
};

}  // namespace pbvs
