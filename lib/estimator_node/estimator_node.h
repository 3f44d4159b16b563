#pragma once
// The estimator process's logic, free of LCM and of the clock: decoded ROBOT_STATUS and
// IMAGE_FEATURES in, TARGET_MODEL / TARGET_POSE / FEATURE_PREDICTION out (as library types,
// lcm_bridge/bus_types.h). The live process (app/estimator_main.cpp) and the log replay
// (estimator_node/replay.h) drive the same object, so a replay reproduces a run exactly.
// Overview and the reasons behind the gating rules: docs/decoupled_ekf.md.
//
// Per image (IMAGE_FEATURES, utime = exposure time):
//  1. X_BE at the exposure time: the joint history interpolated there (joint_history.h) and
//     the arm's forward kinematics. A frame newer than the newest joint sample waits (up to
//     max_wait_s of the caller's clock) for a newer ROBOT_STATUS; after that the joints are
//     extrapolated at most max_extrapolation_s or the frame is dropped. Frames that are not
//     newer than the previous frame are dropped.
//  2. The features mapped to the layout order (feature_mapping.h), unknown labels counted.
//  3. A loss: the estimate goes LOST (lost_timeout) and is published as such while the
//     features are away; the first frame with at least 4 features consistent with the kept
//     model re-acquires the pose with it (DecoupledEstimator::ReacquirePose), model and
//     covariance kept. Only when a frame after a loss longer than reinit_after_lost_s shows
//     4 or more features the kept model cannot explain is the estimator reset, to initialise
//     again on the next frame (the rough estimate, section III).
//  4. DecoupledEstimator::ProcessFrame: initialisation, pose EKF with per-feature gating
//     (pose_ekf.gate_chi2 of estimator.yaml), fewer than min_features features = predict only,
//     model EKF every N frames. The optional rough -> midpoint switch (section II) is the
//     library's midpoint_after_rough option (estimator.yaml), not the node's.
//     A model update that is skipped is counted by kind (ModelSkipKind), its reason logged
//     (event "model_skip") and carried on TARGET_MODEL (last_skip_reason, skips_*).
//  5. Publishes TARGET_MODEL when the model changed (and every model_republish_interval_s),
//     TARGET_POSE for every processed frame (while INITIALISING its pose is the identity with
//     zero rates and std: no estimate yet), and FEATURE_PREDICTION for the next frame while
//     TRACKING (feature_prediction.h): with pose_ekf.ego_motion, moved by the end-effector
//     motion extrapolated from the encoders (end_effector_motion.h), else constant velocity.
//     Nothing with a NaN or infinity is ever returned: such a message is counted and
//     skipped, and a filter whose state is no longer finite is reset.
//  6. hand_eye.enabled: every processed view of an initialised estimate whose model has been
//     updated is offered to the hand-eye refiner (hand_eye_refiner.h); when a refinement is
//     trusted the estimator restarts with its X_EC, model and target pose
//     (DecoupledEstimator::RestartWithHandEye), and TARGET_MODEL carries the X_EC in use,
//     its std and the latest refinement's message (hand_eye_state REFINED). A later
//     refinement replaces it only if it differs by more than 3 of its stds on some axis.
//
// Time: every call takes `now_utime`, the caller's clock (the wall clock live, the log's event
// timestamps in replay). It only stamps publish_utime and runs the frame wait; everything
// the filters compute depends on the messages' own utimes.

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "config/camera_config.h"
#include "config/robot_config.h"
#include "config/target_config.h"
#include "estimation/decoupled_estimator.h"
#include "estimator_node/feature_mapping.h"
#include "estimator_node/feature_prediction.h"
#include "estimator_node/hand_eye_refiner.h"
#include "estimator_node/joint_history.h"
#include "lcm_bridge/bus_types.h"
#include "robot/serial_arm.h"

namespace pbvs {

struct EstimatorNodeOptions {
  JointHistoryOptions joint_history;        // span_s: how much ROBOT_STATUS history is kept
  double max_wait_s = 0.05;                 // s, a frame waits this long for covering joints
  double max_extrapolation_s = 0.02;        // s, then joints may be extrapolated this far
  int max_buffered_frames = 10;             // frames waiting at once; more drop the oldest
  // s without a pose update after which features the kept model cannot explain restart the
  // estimator (see 3.); 0: never
  double reinit_after_lost_s = 2.0;
  double nominal_frame_rate_hz = 30.0;      // Hz, the prediction horizon until frames are seen
  double model_republish_interval_s = 1.0;  // s of image time; 0: only when the model changes
  bool publish_predictions = true;
  // s of ROBOT_STATUS the joint velocity of the ego-motion prediction is fitted over
  // (pose_ekf.ego_motion only; end_effector_motion.h).
  double joint_velocity_window_s = 0.05;
  FeaturePredictionOptions prediction;
  HandEyeRefinerOptions hand_eye;  // X_EC refined from the target (6. above)
  void Validate() const;
};

// Counts since the start, for the periodic status line and the replay summary.
struct EstimatorNodeCounters {
  int64_t robot_status_received = 0;
  int64_t robot_status_rejected = 0;      // wrong joint count or not finite
  int64_t robot_status_out_of_order = 0;  // not newer than the newest sample
  int64_t frames_received = 0;
  int64_t frames_out_of_order = 0;       // not newer than the previous frame: dropped
  int64_t frames_waited = 0;             // had to wait for a newer ROBOT_STATUS
  int64_t frames_extrapolated = 0;       // processed with extrapolated joints
  int64_t frames_dropped_no_joints = 0;  // no joint state at the exposure time
  // ... of which exposed before the first ROBOT_STATUS the node ever received: a start-up
  // race between the processes (the arm's state did not exist for the node yet), not a loss.
  int64_t frames_before_first_status = 0;
  int64_t frames_dropped_buffer_full = 0;
  int64_t frames_processed = 0;
  int64_t unknown_labels = 0;  // features whose label the target does not have
  int64_t pose_updates = 0;
  int64_t predict_only = 0;  // initialised, but too few usable features
  int64_t features_used = 0;
  int64_t features_gated = 0;  // rejected by the innovation gate
  int64_t gate_overrides = 0;  // frames whose gate rejected most features: all were used
  int64_t initialisations = 0;
  int64_t reinitialisations = 0;  // resets after a loss or a non-finite state
  int64_t reacquisitions = 0;     // poses re-acquired after a loss with the kept model
  int64_t midpoint_switches = 0;
  // The pose EKF disagreed with the model EKF's target pose and was started again from it.
  int64_t pose_reseeds = 0;
  int64_t model_updates = 0;
  int64_t model_update_skips = 0;  // attempted, refused (parallax, missing features), and:
  int64_t model_skips_feature_missing = 0;
  int64_t model_skips_low_parallax = 0;
  int64_t model_skips_degenerate = 0;
  int64_t estimator_errors = 0;    // exceptions from the library estimator
  int64_t non_finite_skipped = 0;  // outgoing messages with NaN/inf: not published
  int64_t poses_published = 0;
  int64_t models_published = 0;
  int64_t predictions_published = 0;
  // With pose_ekf.ego_motion: predictions that fell back to constant velocity for want of
  // a joint velocity (too few ROBOT_STATUS samples in joint_velocity_window_s).
  int64_t ego_prediction_fallbacks = 0;
  int64_t hand_eye_refinements = 0;  // adjustments run
  int64_t hand_eye_applied = 0;      // of those, trusted and taken into the estimator
};

// One message to publish: TARGET_MODEL, TARGET_POSE or FEATURE_PREDICTION.
using EstimatorNodeMessage = std::variant<ModelEstimate, PoseEstimate, FeatureFrame>;
// The channel of a message: "TARGET_MODEL", "TARGET_POSE" or "FEATURE_PREDICTION".
const char* ChannelOf(const EstimatorNodeMessage& message);

// Finite checks of outgoing messages (what the node never publishes when false).
bool IsFinite(const PoseEstimate& estimate);
bool IsFinite(const ModelEstimate& estimate);
bool IsFinite(const FeatureFrame& frame);

class EstimatorNode {
 public:
  // Called with noteworthy events: kind ("init", "reinit", "dropped", ...) and a sentence.
  using EventSink =
      std::function<void(const std::string& kind, const std::string& what, int64_t now_utime)>;

  // Throws std::invalid_argument on invalid options or a camera/robot/target that do not fit.
  EstimatorNode(const CameraConfig& camera, const RobotConfig& robot, const TargetConfig& target,
                const EstimatorOptions& estimator, const EstimatorNodeOptions& options);

  // Optional: receives the events (the live process rate-limits them onto stderr).
  void SetEventSink(EventSink sink) { event_sink_ = std::move(sink); }

  // Each returns the messages to publish now, in publishing order (for one frame: model,
  // then pose, then prediction).
  std::vector<EstimatorNodeMessage> OnRobotStatus(const RobotStatus& status, int64_t now_utime);
  std::vector<EstimatorNodeMessage> OnFeatures(const FeatureFrame& frame, int64_t now_utime);
  // Decides the frames whose wait has run out; call it often (live: every loop pass).
  std::vector<EstimatorNodeMessage> OnTick(int64_t now_utime);
  // Decides every waiting frame now, as if its wait had run out (end of a replay).
  std::vector<EstimatorNodeMessage> Flush(int64_t now_utime);

  const EstimatorNodeCounters& counters() const { return counters_; }
  const DecoupledEstimator& estimator() const { return estimator_; }
  // The X_EC in use (camera.yaml's until a refinement is applied) and how it came to be.
  const Pose& X_EC() const { return estimator_.X_EC(); }
  HandEyeState hand_eye_state() const { return hand_eye_state_; }
  const std::optional<TargetHandEyeRefinement>& latest_refinement() const { return refinement_; }
  PoseEstimateStatus status() const;
  int num_waiting_frames() const { return static_cast<int>(waiting_.size()); }
  const EstimatorNodeOptions& options() const { return options_; }
  const TargetLayout& layout() const { return layout_; }
  int num_joints() const { return arm_.num_joints(); }
  // The prediction horizon now: the median of the recent frame intervals, else nominal.
  double frame_period_s() const;

 private:
  struct WaitingFrame {
    FeatureFrame frame;
    int64_t deadline_utime;  // caller's clock
  };
  void ProcessReady(int64_t now_utime, std::vector<EstimatorNodeMessage>* out);
  void Expire(int64_t now_utime, bool all, std::vector<EstimatorNodeMessage>* out);
  void Process(const FeatureFrame& frame, const JointVector& q, int64_t now_utime,
               std::vector<EstimatorNodeMessage>* out);
  void Emit(EstimatorNodeMessage message, int64_t now_utime,
            std::vector<EstimatorNodeMessage>* out);
  PoseEstimate MakePose(const FeatureFrame& frame, int num_features_used, int64_t now_utime) const;
  ModelEstimate MakeModel(int64_t utime, int64_t now_utime) const;
  std::optional<FeatureFrame> MakePrediction(const FeatureFrame& frame, const JointVector& q,
                                             int64_t now_utime);
  void Event(const std::string& kind, const std::string& what, int64_t now_utime) const;
  // 6. above, after the frame's estimator step.
  void RefineHandEye(const View& view, const JointVector& q, int64_t now_utime);

  EstimatorNodeOptions options_;
  SerialArm arm_;
  TargetLayout layout_;
  FeatureLabelMap label_map_;
  std::vector<double> feature_radii_;  // m, layout order
  DecoupledEstimator estimator_;
  std::string consistency_warning_;  // the estimator's at the latest model update
  std::optional<int64_t> first_status_utime_;  // the first ROBOT_STATUS's joint utime
  JointHistory joints_;
  std::deque<WaitingFrame> waiting_;
  EventSink event_sink_;
  EstimatorNodeCounters counters_;
  std::optional<int64_t> last_received_frame_utime_;
  std::optional<int64_t> last_processed_frame_utime_;
  std::deque<int64_t> frame_intervals_us_;
  int64_t last_good_utime_ = 0;  // last initialisation or pose update (image time)
  int last_published_model_version_ = 0;
  int64_t last_model_publish_utime_ = 0;  // image time
  int64_t last_model_change_utime_ = 0;   // image time of the frame that changed the model
  std::string last_skip_reason_;  // the latest model update attempt's, "" if it updated
  HandEyeRefiner refiner_;
  double encoder_resolution_ = 0.0;  // rad, robot.yaml's: the views' flange pose noise
  HandEyeState hand_eye_state_ = HandEyeState::kConfig;
  std::optional<TargetHandEyeRefinement> refinement_;  // the latest
  std::optional<TargetHandEyeRefinement> applied_;     // the one in use
};

}  // namespace pbvs
