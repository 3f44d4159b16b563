#pragma once
// The common interface of the online estimators of the target model beta_O and the target's
// pose W_EO in the end-effector frame: the decoupled EKF (decoupled_estimator.h) and the
// baselines the paper compares it with (augmented-state EKF, dual EKF, ideal-model pose
// EKF). One camera frame with its encoder pose in, the current estimate out.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "estimation/init/estimator_start.h"
#include "estimation/core/model_ekf.h"
#include "estimation/core/model_measurement.h"
#include "geometry/pose.h"

namespace pbvs {

enum class EstimatorStatus { kInitialising = 0, kTracking = 1, kLost = 2 };
const char* ToString(EstimatorStatus status);

// What happened in the last ProcessFrame call. The model_update fields are filled by the
// estimators that update the model from view pairs (the decoupled EKF).
struct EstimatorFrameReport {
  bool initialized_now = false;
  bool pose_updated = false;
  int num_features_used = 0;
  int num_features_gated = 0;
  bool gate_overridden = false;       // the pose EKF's gate rejected most features: all used
  bool switched_to_midpoint = false;  // midpoint_after_rough replaced the rough start
  // The state became NaN or infinite (or hit gimbal lock) in this frame: the estimator reset
  // itself and initialises again on a later frame.
  bool reset_non_finite = false;
  // estimate_target_pose: the pose EKF disagreed with the model EKF's own target pose
  // (X_BE^-1 X_BO) beyond chi-square(6, 0.999) and was started again from it
  // (decoupled_estimator.h); pose_disagreement is that Mahalanobis distance squared.
  bool pose_reseeded = false;
  double pose_disagreement = 0.0;
  // LOST, and this frame showed at least 4 features: the pose was re-acquired from them with
  // the kept model (pose_from_model.h), the model and its covariance untouched; or why it
  // could not be (then the frame does not update the pose either).
  bool pose_reacquired = false;
  std::string reacquire_refusal;
  bool model_update_attempted = false;
  bool model_updated = false;
  ModelSkip model_skip;  // when attempted but not updated: why
  ModelUpdateResult model_update;
};

class TargetEstimator {
 public:
  virtual ~TargetEstimator() = default;

  // "dekf", "augmented", "dual", "ideal_model": the estimator's name in tables and configs.
  virtual std::string name() const = 0;
  // One camera frame with the encoder-derived X_BE at its exposure time. Frames must come in
  // time order; an older frame, or one without p positions and p flags, throws
  // std::invalid_argument and changes nothing.
  virtual EstimatorFrameReport ProcessFrame(const View& view) = 0;
  // Initialises from a start found elsewhere (a perturbed truth in the experiments, a prior
  // model) as if `view` had produced it, replacing any current estimate; `view` counts as
  // processed (the next frame must be newer). Throws std::invalid_argument for a start
  // without p points or a non-positive model_std.
  virtual void StartFrom(const StartEstimate& start, const View& view) = 0;
  // Forgets everything learnt: the next usable frame initialises again.
  virtual void Reset() = 0;

  virtual bool initialized() const = 0;
  virtual EstimatorStatus status() const = 0;
  // W_EO = [X Y Z phi theta psi] and its per-axis std; meaningless before initialisation.
  virtual PoseVector pose() const = 0;
  virtual PoseVector pose_std() const = 0;
  Pose X_EO() const { return PoseFromVector(pose()); }
  // The model the estimator currently believes (3 x p, in O), beta_O and its covariance
  // ((3p-6) x (3p-6); zero for an estimator that is given the model).
  virtual Eigen::Matrix3Xd points_O() const = 0;
  virtual Eigen::VectorXd beta_O() const = 0;
  virtual Eigen::MatrixXd model_covariance() const = 0;
  virtual bool model_converged() const = 0;
};

}  // namespace pbvs
