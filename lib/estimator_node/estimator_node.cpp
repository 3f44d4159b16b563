#include "estimator_node/estimator_node.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "estimator_node/end_effector_motion.h"
#include "lcm_bridge/bus_names.h"
#include "lcm_bridge/channels.h"

namespace pbvs {
namespace {

constexpr int kFrameIntervalsKept = 15;           // for the median frame period
constexpr int64_t kMaxFrameIntervalUs = 1000000;  // longer gaps are not a frame period

int64_t Microseconds(double seconds) { return std::llround(seconds * 1e6); }

void RequireNonNegative(double value, const char* name) {
  if (!std::isfinite(value) || value < 0.0) {
    std::ostringstream msg;
    msg << "estimator node: " << name << ": expected a finite number >= 0, received " << value;
    throw std::invalid_argument(msg.str());
  }
}

PoseEstimateStatus ToPoseEstimateStatus(EstimatorStatus status) {
  switch (status) {
    case EstimatorStatus::kInitialising:
      return PoseEstimateStatus::kInitialising;
    case EstimatorStatus::kTracking:
      return PoseEstimateStatus::kTracking;
    case EstimatorStatus::kLost:
      return PoseEstimateStatus::kLost;
  }
  return PoseEstimateStatus::kInitialising;
}

std::string Seconds(int64_t utime) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(3);
  out << 1e-6 * static_cast<double>(utime) << " s";
  return out.str();
}

}  // namespace

void EstimatorNodeOptions::Validate() const {
  joint_history.Validate();
  RequireNonNegative(max_wait_s, "max_wait_s");
  RequireNonNegative(max_extrapolation_s, "max_extrapolation_s");
  RequireNonNegative(reinit_after_lost_s, "reinit_after_lost_s");
  RequireNonNegative(model_republish_interval_s, "model_republish_interval_s");
  if (!std::isfinite(joint_velocity_window_s) || joint_velocity_window_s <= 0.0) {
    std::ostringstream msg;
    msg << "estimator node: joint_velocity_window_s: expected a finite number of seconds > 0, "
        << "received " << joint_velocity_window_s;
    throw std::invalid_argument(msg.str());
  }
  if (max_buffered_frames < 1) {
    throw std::invalid_argument("estimator node: max_buffered_frames: expected >= 1, received " +
                                std::to_string(max_buffered_frames));
  }
  if (!std::isfinite(nominal_frame_rate_hz) || nominal_frame_rate_hz <= 0.0) {
    std::ostringstream msg;
    msg << "estimator node: nominal_frame_rate_hz: expected a finite rate > 0 Hz, received "
        << nominal_frame_rate_hz;
    throw std::invalid_argument(msg.str());
  }
  prediction.Validate();
  hand_eye.Validate();
}

const char* ChannelOf(const EstimatorNodeMessage& message) {
  if (std::holds_alternative<ModelEstimate>(message)) return kTargetModelChannel;
  if (std::holds_alternative<PoseEstimate>(message)) return kTargetPoseChannel;
  return kFeaturePredictionChannel;
}

bool IsFinite(const PoseEstimate& estimate) {
  return estimate.X_EO.matrix().allFinite() && estimate.velocity.allFinite() &&
         estimate.std.allFinite();
}

bool IsFinite(const ModelEstimate& estimate) {
  return estimate.points_O.allFinite() && estimate.std_O.allFinite();
}

bool IsFinite(const FeatureFrame& frame) {
  for (const ImageFeature& feature : frame.features) {
    if (!feature.uv.allFinite() || !feature.window_half_size.allFinite() ||
        !feature.std_px.allFinite()) {
      return false;
    }
  }
  return true;
}

EstimatorNode::EstimatorNode(const CameraConfig& camera, const RobotConfig& robot,
                             const TargetConfig& target, const EstimatorOptions& estimator,
                             const EstimatorNodeOptions& options)
    : options_(options),
      arm_(robot.arm),
      layout_(target.layout()),
      label_map_(layout_),
      feature_radii_(static_cast<size_t>(layout_.num_points()), 0.0),
      estimator_(PinholeCamera(camera.intrinsics), layout_, camera.X_EC, estimator),
      joints_(arm_.num_joints(), options.joint_history),
      refiner_(PinholeCamera(camera.intrinsics), layout_, camera.X_EC,
               estimator.pose_ekf.pixel_std, options.hand_eye),
      encoder_resolution_(robot.encoder_resolution) {
  options_.Validate();
  if (target.dot_diameters.size() == feature_radii_.size()) {
    for (size_t j = 0; j < feature_radii_.size(); ++j) {
      feature_radii_[j] = 0.5 * target.dot_diameters[j];
    }
  }
}

PoseEstimateStatus EstimatorNode::status() const {
  if (!estimator_.initialized()) return PoseEstimateStatus::kInitialising;
  return ToPoseEstimateStatus(estimator_.status());
}

double EstimatorNode::frame_period_s() const {
  if (frame_intervals_us_.empty()) return 1.0 / options_.nominal_frame_rate_hz;
  std::vector<int64_t> intervals(frame_intervals_us_.begin(), frame_intervals_us_.end());
  const auto middle = intervals.begin() + static_cast<std::ptrdiff_t>(intervals.size() / 2);
  std::nth_element(intervals.begin(), middle, intervals.end());
  return 1e-6 * static_cast<double>(*middle);
}

void EstimatorNode::Event(const std::string& kind, const std::string& what,
                          int64_t now_utime) const {
  if (event_sink_) event_sink_(kind, what, now_utime);
}

std::vector<EstimatorNodeMessage> EstimatorNode::OnRobotStatus(const RobotStatus& status,
                                                               int64_t now_utime) {
  std::vector<EstimatorNodeMessage> out;
  ++counters_.robot_status_received;
  try {
    const bool added = joints_.Add(status.joints.utime, status.joints.position);
    if (added && !first_status_utime_) first_status_utime_ = status.joints.utime;
    if (!added) {
      ++counters_.robot_status_out_of_order;
      Event("robot_status_out_of_order",
            "dropped a ROBOT_STATUS at utime " + std::to_string(status.joints.utime) +
                ": expected a utime after the newest, " + std::to_string(joints_.newest_utime()),
            now_utime);
    }
  } catch (const std::invalid_argument& e) {
    ++counters_.robot_status_rejected;
    Event("robot_status_rejected", std::string("rejected a ROBOT_STATUS: ") + e.what(), now_utime);
  }
  ProcessReady(now_utime, &out);
  Expire(now_utime, /* all = */ false, &out);
  return out;
}

std::vector<EstimatorNodeMessage> EstimatorNode::OnFeatures(const FeatureFrame& frame,
                                                            int64_t now_utime) {
  std::vector<EstimatorNodeMessage> out;
  ++counters_.frames_received;
  if (last_received_frame_utime_ && frame.utime <= *last_received_frame_utime_) {
    ++counters_.frames_out_of_order;
    Event("frame_out_of_order",
          "dropped an IMAGE_FEATURES frame at utime " + std::to_string(frame.utime) +
              ": expected a utime after the previous frame's, " +
              std::to_string(*last_received_frame_utime_),
          now_utime);
    Expire(now_utime, /* all = */ false, &out);
    return out;
  }
  last_received_frame_utime_ = frame.utime;
  waiting_.push_back({frame, now_utime + Microseconds(options_.max_wait_s)});
  if (static_cast<int>(waiting_.size()) > options_.max_buffered_frames) {
    ++counters_.frames_dropped_buffer_full;
    Event("frame_buffer_full",
          "dropped the IMAGE_FEATURES frame at utime " +
              std::to_string(waiting_.front().frame.utime) + ": " +
              std::to_string(options_.max_buffered_frames) +
              " frames already wait for ROBOT_STATUS",
          now_utime);
    waiting_.pop_front();
  }
  ProcessReady(now_utime, &out);
  if (!waiting_.empty() && waiting_.back().frame.utime == frame.utime) {
    ++counters_.frames_waited;
  }
  Expire(now_utime, /* all = */ false, &out);
  return out;
}

std::vector<EstimatorNodeMessage> EstimatorNode::OnTick(int64_t now_utime) {
  std::vector<EstimatorNodeMessage> out;
  Expire(now_utime, /* all = */ false, &out);
  return out;
}

std::vector<EstimatorNodeMessage> EstimatorNode::Flush(int64_t now_utime) {
  std::vector<EstimatorNodeMessage> out;
  ProcessReady(now_utime, &out);
  Expire(now_utime, /* all = */ true, &out);
  return out;
}

void EstimatorNode::ProcessReady(int64_t now_utime, std::vector<EstimatorNodeMessage>* out) {
  while (!waiting_.empty()) {
    const JointQuery query = joints_.At(waiting_.front().frame.utime);
    if (query.lookup == JointLookup::kInterpolated) {
      const FeatureFrame frame = std::move(waiting_.front().frame);
      waiting_.pop_front();
      Process(frame, query.position, now_utime, out);
    } else if (query.lookup == JointLookup::kTooOld) {
      ++counters_.frames_dropped_no_joints;
      if (first_status_utime_ && waiting_.front().frame.utime < *first_status_utime_) {
        ++counters_.frames_before_first_status;
      }
      Event("frame_no_joints",
            "dropped the IMAGE_FEATURES frame at utime " +
                std::to_string(waiting_.front().frame.utime) +
                ": older than the joint history (oldest ROBOT_STATUS " +
                std::to_string(joints_.oldest_utime()) + ")",
            now_utime);
      waiting_.pop_front();
    } else {
      return;  // not yet covered (or no joint state yet): the frames behind it are newer
    }
  }
}

void EstimatorNode::Expire(int64_t now_utime, bool all, std::vector<EstimatorNodeMessage>* out) {
  while (!waiting_.empty() && (all || now_utime >= waiting_.front().deadline_utime)) {
    const int64_t utime = waiting_.front().frame.utime;
    const JointQuery query = joints_.At(utime, Microseconds(options_.max_extrapolation_s));
    if (query.lookup == JointLookup::kInterpolated || query.lookup == JointLookup::kExtrapolated) {
      if (query.lookup == JointLookup::kExtrapolated) ++counters_.frames_extrapolated;
      const FeatureFrame frame = std::move(waiting_.front().frame);
      waiting_.pop_front();
      Process(frame, query.position, now_utime, out);
    } else {
      ++counters_.frames_dropped_no_joints;
      if (!first_status_utime_ || utime < *first_status_utime_) {
        ++counters_.frames_before_first_status;
      }
      std::string why = ToString(query.lookup);
      if (!joints_.empty()) {
        why += " (newest ROBOT_STATUS " + std::to_string(joints_.newest_utime()) + ")";
      }
      Event("frame_no_joints",
            "dropped the IMAGE_FEATURES frame at utime " + std::to_string(utime) +
                ": no joint state at its exposure time after waiting: " + why,
            now_utime);
      waiting_.pop_front();
    }
    ProcessReady(now_utime, out);
  }
}

void EstimatorNode::Process(const FeatureFrame& frame, const JointVector& q, int64_t now_utime,
                            std::vector<EstimatorNodeMessage>* out) {
  ++counters_.frames_processed;
  if (last_processed_frame_utime_) {
    const int64_t interval = frame.utime - *last_processed_frame_utime_;
    if (interval > 0 && interval < kMaxFrameIntervalUs) {
      frame_intervals_us_.push_back(interval);
      if (static_cast<int>(frame_intervals_us_.size()) > kFrameIntervalsKept) {
        frame_intervals_us_.pop_front();
      }
    }
  }
  last_processed_frame_utime_ = frame.utime;

  const MappedFeatures mapped = label_map_.Map(frame.features);
  counters_.unknown_labels += mapped.num_unknown;
  if (mapped.num_unknown > 0) {
    Event("unknown_label",
          "ignored " + std::to_string(mapped.num_unknown) +
              " feature(s) with labels the target config does not have in the frame at utime " +
              std::to_string(frame.utime),
          now_utime);
  }
  View view;
  view.utime = frame.utime;
  view.uv_px = mapped.uv_px;
  view.found = mapped.found;
  view.X_BE = arm_.ForwardKinematics(q);

  // A long loss: the estimator re-acquires the pose with the kept model as soon as a frame
  // shows enough features (DecoupledEstimator::ReacquirePose). Only if that frame's features
  // cannot be reconciled with the model does the node start again from the rough estimate
  // of section III (on the next frame), throwing the model away.
  const bool long_loss = estimator_.initialized() && options_.reinit_after_lost_s > 0.0 &&
                         frame.utime - last_good_utime_ > Microseconds(options_.reinit_after_lost_s);
  const int64_t lost_for = frame.utime - last_good_utime_;

  const PoseEstimateStatus status_before = status();
  const bool was_initialized = estimator_.initialized();
  EstimatorFrameReport report;
  try {
    report = estimator_.ProcessFrame(view);
  } catch (const std::exception& e) {
    ++counters_.estimator_errors;
    Event("estimator_error",
          "estimator failed on the frame at utime " + std::to_string(frame.utime) + ": " + e.what(),
          now_utime);
    return;
  }
  if (report.initialized_now) {
    ++counters_.initialisations;
    last_good_utime_ = frame.utime;
    Event("init",
          "initialised at utime " + std::to_string(frame.utime) + " from " +
              std::to_string(mapped.num_found) + " features (model version " +
              std::to_string(estimator_.model_version()) + ")",
          now_utime);
  }
  if (report.pose_reacquired) {
    ++counters_.reacquisitions;
    Event("reacquired",
          "re-acquired the pose after " + Seconds(lost_for) + " with the kept model (version " +
              std::to_string(estimator_.model_version()) + ") from " +
              std::to_string(mapped.num_found) + " features at utime " +
              std::to_string(frame.utime),
          now_utime);
  }
  if (report.pose_updated) {
    ++counters_.pose_updates;
    last_good_utime_ = frame.utime;
  } else if (was_initialized) {
    ++counters_.predict_only;
    if (long_loss && !report.reacquire_refusal.empty()) {
      estimator_.Reset();
      ++counters_.reinitialisations;
      Event("reinit",
            "no pose update for " + Seconds(lost_for) + " and the features seen cannot be "
            "reconciled with the kept model (" + report.reacquire_refusal +
                "): re-initialising the estimator",
            now_utime);
    }
  }
  counters_.features_used += report.num_features_used;
  counters_.features_gated += report.num_features_gated;
  if (report.gate_overridden) ++counters_.gate_overrides;
  if (report.switched_to_midpoint) {
    ++counters_.midpoint_switches;
    Event("midpoint",
          "switched from the rough to the midpoint model at utime " + std::to_string(frame.utime),
          now_utime);
  }
  if (report.model_updated) {
    ++counters_.model_updates;
    last_skip_reason_.clear();
    // Said once when the model's innovations stop (or start again) fitting the configured
    // pixel noise; the health note carries the current sentence meanwhile.
    const std::string warning = estimator_.consistency_warning();
    if (warning.empty() != consistency_warning_.empty()) {
      Event("consistency", warning.empty() ? "model innovations fit the configured pixel noise again"
                                           : warning,
            now_utime);
    }
    consistency_warning_ = warning;
  }
  if (report.pose_reseeded) {
    ++counters_.pose_reseeds;
    std::ostringstream what;
    what << "the pose EKF disagreed with the model EKF's target pose (Mahalanobis distance "
         << "squared " << report.pose_disagreement << " > 22.46) at utime " << frame.utime
         << ": started it again from the model's pose";
    Event("pose_reseed", what.str(), now_utime);
  }
  if (report.model_update_attempted && !report.model_updated) {
    ++counters_.model_update_skips;
    switch (report.model_skip.kind) {
      case ModelSkipKind::kFeatureMissing:
        ++counters_.model_skips_feature_missing;
        break;
      case ModelSkipKind::kLowParallax:
        ++counters_.model_skips_low_parallax;
        break;
      case ModelSkipKind::kDegenerate:
      case ModelSkipKind::kNone:
        ++counters_.model_skips_degenerate;
        break;
    }
    last_skip_reason_ = report.model_skip.reason;
    Event("model_skip",
          "skipped the model update at utime " + std::to_string(frame.utime) + " (" +
              ToString(report.model_skip.kind) + "): " + report.model_skip.reason,
          now_utime);
  }

  // The estimator resets itself when its state leaves the finite numbers.
  if (report.reset_non_finite) {
    ++counters_.reinitialisations;
    Event("reinit",
          "the estimate became NaN or infinite at utime " + std::to_string(frame.utime) +
              ": re-initialising",
          now_utime);
  }
  RefineHandEye(view, q, now_utime);

  const PoseEstimateStatus status_now = status();
  if (status_now != status_before && !report.initialized_now) {
    Event(
        "status",
        std::string("status ") + ToString(status_now) + " at utime " + std::to_string(frame.utime),
        now_utime);
  }

  if (estimator_.initialized()) {
    const bool changed = estimator_.model_version() != last_published_model_version_;
    if (changed) last_model_change_utime_ = frame.utime;
    const bool republish = options_.model_republish_interval_s > 0.0 &&
                           frame.utime - last_model_publish_utime_ >=
                               Microseconds(options_.model_republish_interval_s);
    if (changed || republish) {
      Emit(MakeModel(last_model_change_utime_, now_utime), now_utime, out);
      last_published_model_version_ = estimator_.model_version();
      last_model_publish_utime_ = frame.utime;
    }
  }
  if (!estimator_.initialized()) {
    // Why the estimate has not started, for the log and, through the feature count, the bus.
    std::string missing;
    for (int j = 0; j < layout_.num_points(); ++j) {
      if (!mapped.found[j]) missing += (missing.empty() ? "" : ", ") + std::to_string(layout_.labels()[j]);
    }
    Event("waiting_to_start",
          missing.empty()
              ? "not started at utime " + std::to_string(frame.utime) +
                    ": every feature found, the start is waiting for a usable view"
              : "not started: feature " + missing + " not found in the frame at utime " +
                    std::to_string(frame.utime) + " (the start needs every feature of the target)",
          now_utime);
  }
  Emit(MakePose(frame, estimator_.initialized() ? report.num_features_used : mapped.num_found,
                now_utime),
       now_utime, out);
  if (options_.publish_predictions && status_now == PoseEstimateStatus::kTracking) {
    std::optional<FeatureFrame> prediction = MakePrediction(frame, q, now_utime);
    if (prediction) Emit(std::move(*prediction), now_utime, out);
  }
}

void EstimatorNode::RefineHandEye(const View& view, const JointVector& q, int64_t now_utime) {
  if (!options_.hand_eye.enabled) return;
  if (!estimator_.initialized()) {
    // A reset (a loss the kept model could not explain, a non-finite state): the views
    // were of what may no longer be there.
    if (refiner_.num_views() > 0) refiner_.Clear();
    return;
  }
  // Views from the first model update on: before it the model is the rough start's, too far
  // off for the adjustment to start from.
  if (estimator_.model_ekf().num_updates() == 0 && !applied_) return;
  // The view's flange pose error: each joint read to within the encoders' step, uniform
  // (variance step^2 / 12), through the arm's Jacobian into E's [omega; t].
  Matrix6 flange_covariance = Matrix6::Zero();
  if (encoder_resolution_ > 0.0) {
    const ArmJacobian J_B = arm_.Jacobian(q);
    const Matrix3 R_EB = view.X_BE.linear().transpose();
    Eigen::Matrix<double, 6, Eigen::Dynamic> J_E(6, J_B.cols());
    J_E.topRows<3>() = R_EB * J_B.bottomRows<3>();
    J_E.bottomRows<3>() = R_EB * J_B.topRows<3>();
    flange_covariance =
        (encoder_resolution_ * encoder_resolution_ / 12.0) * J_E * J_E.transpose();
  }
  refiner_.AddView(view, flange_covariance);
  const Pose X_BO = view.X_BE * estimator_.X_EO();
  std::optional<TargetHandEyeRefinement> refinement =
      refiner_.MaybeRefine(view.utime, estimator_.points_O(), X_BO, estimator_.X_EC());
  if (!refinement) return;
  ++counters_.hand_eye_refinements;
  refinement_ = refinement;
  if (hand_eye_state_ == HandEyeState::kConfig) hand_eye_state_ = HandEyeState::kRefining;
  bool apply = refinement->trusted && refinement->model_covariance.size() > 0;
  if (apply && applied_) {
    // Only a refinement that says the one in use is wrong, or knows it twice as well,
    // replaces it: a difference beyond 3 of the new stds on some axis of C, or every std at
    // most half the applied one's (restarting the filters costs their state).
    const Pose X_CC = applied_->X_EC.inverse(Eigen::Isometry) * refinement->X_EC;
    const Eigen::AngleAxisd turn(X_CC.linear());
    const Vector3 omega = turn.angle() * turn.axis();
    const bool differs =
        ((X_CC.translation().cwiseAbs().array() > 3.0 * refinement->translation_std.array()) ||
         (omega.cwiseAbs().array() > 3.0 * refinement->rotation_std.array()))
            .any();
    const bool better =
        (refinement->translation_std.array() <= 0.5 * applied_->translation_std.array()).all() &&
        (refinement->rotation_std.array() <= 0.5 * applied_->rotation_std.array()).all();
    apply = differs || better;
  }
  Event("hand_eye", refinement->message + (apply ? ": applied" : ""), now_utime);
  if (!apply) return;
  try {
    estimator_.RestartWithHandEye(refinement->X_EC, refinement->beta_O,
                                  refinement->model_covariance, refinement->X_BO, view);
  } catch (const std::exception& e) {
    ++counters_.estimator_errors;
    Event("estimator_error", std::string("hand-eye restart failed: ") + e.what(), now_utime);
    return;
  }
  ++counters_.hand_eye_applied;
  applied_ = refinement;
  hand_eye_state_ = HandEyeState::kRefined;
  last_good_utime_ = view.utime;
}

void EstimatorNode::Emit(EstimatorNodeMessage message, int64_t now_utime,
                         std::vector<EstimatorNodeMessage>* out) {
  const bool finite = std::visit([](const auto& m) { return IsFinite(m); }, message);
  if (!finite) {
    ++counters_.non_finite_skipped;
    Event("non_finite",
          std::string("not publishing a ") + ChannelOf(message) + " holding NaN or infinity",
          now_utime);
    return;
  }
  if (std::holds_alternative<ModelEstimate>(message)) ++counters_.models_published;
  if (std::holds_alternative<PoseEstimate>(message)) ++counters_.poses_published;
  if (std::holds_alternative<FeatureFrame>(message)) ++counters_.predictions_published;
  out->push_back(std::move(message));
}

PoseEstimate EstimatorNode::MakePose(const FeatureFrame& frame, int num_features_used,
                                     int64_t now_utime) const {
  PoseEstimate estimate;
  estimate.utime = frame.utime;
  estimate.publish_utime = now_utime;
  estimate.status = status();
  estimate.model_version = estimator_.model_version();
  estimate.num_features_used = num_features_used;
  if (!estimator_.initialized()) return estimate;  // identity pose, zero rates and std
  const PoseEkf& pose_ekf = estimator_.pose_ekf();
  estimate.X_EO = pose_ekf.X_EO();
  estimate.velocity = PoseRatesOf(pose_ekf.state());
  estimate.std = pose_ekf.pose_std();
  return estimate;
}

ModelEstimate EstimatorNode::MakeModel(int64_t utime, int64_t now_utime) const {
  const ModelEkf& model_ekf = estimator_.model_ekf();
  ModelEstimate estimate;
  estimate.utime = utime;
  estimate.publish_utime = now_utime;
  estimate.labels = layout_.labels();
  estimate.points_O = model_ekf.points_O();
  estimate.std_O = model_ekf.points_std();
  estimate.update_count = model_ekf.num_updates();
  estimate.model_version = estimator_.model_version();
  estimate.converged = estimator_.model_converged();
  estimate.converged_std = estimator_.options().model_converged_std;
  estimate.skips_feature_missing = static_cast<int>(counters_.model_skips_feature_missing);
  estimate.skips_low_parallax = static_cast<int>(counters_.model_skips_low_parallax);
  estimate.skips_degenerate = static_cast<int>(counters_.model_skips_degenerate);
  estimate.last_skip_reason = last_skip_reason_;
  estimate.origin_label = layout_.origin_label();
  estimate.axis_label = layout_.axis_label();
  estimate.plane_label = layout_.plane_label();
  // The monitor withholds `converged` (decoupled_estimator.h): say so, with the pixel noise
  // the innovations fit and what usually makes them misfit.
  const NisMonitor& nis = estimator_.nis_monitor();
  if (nis.full() && std::isfinite(nis.nis_per_dof())) {
    estimate.innovation_fit_px =
        estimator_.options().pose_ekf.pixel_std * std::sqrt(nis.nis_per_dof());
  }
  estimate.X_EC = estimator_.X_EC();
  if (applied_) {
    estimate.std_p_EC = applied_->translation_std;
    estimate.std_theta_EC = applied_->rotation_std;
  }
  estimate.hand_eye_state = hand_eye_state_;
  if (refinement_) estimate.hand_eye_message = refinement_->message;
  if (nis.too_large()) {
    estimate.consistency_warning =
        estimator_.consistency_warning() +
        "; likely causes: camera.yaml's X_EC (the hand-eye calibration) or intrinsics off, "
        "or the tracker's noise above pose_ekf.pixel_std";
  }
  return estimate;
}

std::optional<FeatureFrame> EstimatorNode::MakePrediction(const FeatureFrame& frame,
                                                          const JointVector& q, int64_t now_utime) {
  const double dt = frame_period_s();
  FeaturePrediction prediction;
  try {
    const std::vector<Matrix3> covariances = options_.prediction.include_model_covariance
                                                 ? estimator_.model_ekf().point_covariances()
                                                 : std::vector<Matrix3>();
    // With ego_motion the filter's rates hold only the residual motion: the arm's own motion
    // over the horizon must come from the encoders, as it does in the filter's prediction.
    std::optional<Pose> X_EpredEnow;
    if (estimator_.options().pose_ekf.ego_motion) {
      X_EpredEnow = PredictEndEffectorMotion(arm_, joints_, q, frame.utime, dt,
                                             options_.joint_velocity_window_s);
      if (!X_EpredEnow) ++counters_.ego_prediction_fallbacks;
    }
    prediction =
        X_EpredEnow ? PredictFeaturesWithEgoMotion(
                          estimator_.pose_ekf(), dt, *X_EpredEnow, estimator_.points_O(),
                          covariances, layout_.labels(), feature_radii_, options_.prediction)
                    : PredictFeatures(estimator_.pose_ekf(), dt, estimator_.points_O(), covariances,
                                      layout_.labels(), feature_radii_, options_.prediction);
  } catch (const std::exception& e) {
    ++counters_.estimator_errors;
    Event("estimator_error",
          std::string("feature prediction failed at utime ") + std::to_string(frame.utime) + ": " +
              e.what(),
          now_utime);
    return std::nullopt;
  }
  if (!prediction.finite) {
    ++counters_.non_finite_skipped;
    Event("non_finite", "not publishing a FEATURE_PREDICTION holding NaN or infinity", now_utime);
    return std::nullopt;
  }
  FeatureFrame predicted;
  predicted.utime = frame.utime + Microseconds(dt);
  predicted.publish_utime = now_utime;
  predicted.image_seq = frame.image_seq + 1;
  predicted.features = std::move(prediction.features);
  return predicted;
}

}  // namespace pbvs
