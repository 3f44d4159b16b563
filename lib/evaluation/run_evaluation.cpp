#include "evaluation/run_evaluation.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "metrics/error_metrics.h"
#include "lcm_bridge/bus_names.h"
#include "target/target_layout.h"
#include "lcm_bridge/channels.h"

namespace pbvs {
namespace {

// The model points of `labels` taken from a message with labels `from_labels`.
bool Reorder(const std::vector<int>& labels, const std::vector<int>& from_labels,
             const Eigen::Matrix3Xd& from_points, Eigen::Matrix3Xd* points) {
  points->resize(3, static_cast<int>(labels.size()));
  for (size_t j = 0; j < labels.size(); ++j) {
    const auto it = std::find(from_labels.begin(), from_labels.end(), labels[j]);
    if (it == from_labels.end()) return false;
    points->col(static_cast<int>(j)) = from_points.col(static_cast<int>(it - from_labels.begin()));
  }
  return true;
}

void EvaluateModel(const BusLog& log, const EvaluationOptions& options, RunEvaluation* r) {
  if (log.target_model.empty() || log.sim_truth.empty()) return;
  const SimTruth& truth = log.sim_truth.front();
  double last_bad = -1.0;
  bool any = false;
  for (const ModelEstimate& model : log.target_model) {
    if (model.labels.size() < 3) continue;
    const TargetLayout layout(model.labels, model.origin_label, model.axis_label,
                              model.plane_label);
    Eigen::Matrix3Xd true_points;
    if (!Reorder(model.labels, truth.labels, truth.points_O, &true_points)) continue;
    if (r->coordinate_names.empty()) r->coordinate_names = layout.CoordinateNames();
    const Eigen::VectorXd errors = ModelCoordinateErrors(layout, model.points_O, true_points);
    const double t = 1e-6 * (static_cast<double>(model.utime) - r->start_utime);
    r->model_t.push_back(t);
    r->model_errors.push_back(errors);
    r->model_rms.push_back(RootMeanSquare(errors));
    if (r->model_rms.back() >= options.converge_rms) last_bad = t;
    any = true;
  }
  if (!any) return;
  if (r->model_rms.back() < options.converge_rms) {
    // The first model message after the last one at or above the threshold.
    r->time_to_converge = r->model_t.front();
    for (size_t k = 0; k < r->model_t.size(); ++k) {
      if (r->model_t[k] > last_bad) {
        r->time_to_converge = r->model_t[k];
        break;
      }
    }
  }
}

void EvaluatePoseAndServo(const BusLog& log, const EvaluationOptions& options, RunEvaluation* r) {
  std::unordered_map<int64_t, const SimTruth*> truth_by_utime;
  for (const SimTruth& t : log.sim_truth) truth_by_utime[t.utime] = &t;
  for (const PoseEstimate& pose : log.target_pose) {
    if (pose.status != PoseEstimateStatus::kTracking) continue;
    const auto it = truth_by_utime.find(pose.utime);
    if (it == truth_by_utime.end()) continue;
    r->pose_t.push_back(1e-6 * (static_cast<double>(pose.utime) - r->start_utime));
    r->pose_errors.push_back(PoseVectorErrors(pose.X_EO, it->second->X_EO));
  }
  // Each PBVS_STATUS names the pose (image) it acted on: compare the true X_EO of that
  // image with the desired one.
  for (const ServoStatus& status : log.servo_status) {
    const auto it = truth_by_utime.find(status.utime);
    if (it == truth_by_utime.end()) continue;
    const Pose X_EdE = status.X_EO_desired * it->second->X_EO.inverse();
    r->servo_t.push_back(1e-6 * (static_cast<double>(status.utime) - r->start_utime));
    r->servo_translation_error.push_back(X_EdE.translation().norm());
    r->servo_rotation_error.push_back(Eigen::AngleAxisd(X_EdE.linear()).angle());
    r->servo_mode.push_back(static_cast<int>(status.mode));
  }
  for (const ServoStatus& status : log.servo_status) {
    if (status.mode == ServoMode::kConverged) {
      r->time_to_controller_converged =
          1e-6 * (static_cast<double>(status.publish_utime) - r->start_utime);
      break;
    }
  }
  if (!log.servo_status.empty()) {
    const ServoStatus& last = log.servo_status.back();
    r->final_servo_mode = ToString(last.mode);
    r->final_servo_reason = ToString(last.reason);
    r->final_servo_message = last.message;
  }
  if (!r->servo_t.empty()) {
    r->servo_final_translation_error = r->servo_translation_error.back();
    r->servo_final_rotation_error = r->servo_rotation_error.back();
    r->controller_converged = r->servo_mode.back() == static_cast<int>(ServoMode::kConverged);
    r->servo_converged = r->controller_converged &&
                         r->servo_final_translation_error <= options.servo_translation_tolerance &&
                         r->servo_final_rotation_error <= options.servo_rotation_tolerance;
  }
}

void EvaluateChannels(const BusLog& log, RunEvaluation* r) {
  for (const auto& [channel, record] : log.channels) {
    ChannelSummary& summary = r->channels[channel];
    summary.count = record.count;
    summary.invalid = record.invalid;
    summary.rate_hz = record.Rate();
  }
  if (!log.images.empty()) {
    int64_t gaps = 0;
    for (size_t i = 1; i < log.images.size(); ++i) {
      gaps += std::max<int64_t>(0, log.images[i].seq - log.images[i - 1].seq - 1);
    }
    r->channels[kCameraImageChannel].dropped = gaps;
    std::unordered_set<int64_t> feature_times, truth_times, pose_times;
    for (const FeatureFrame& f : log.features) feature_times.insert(f.utime);
    for (const SimTruth& t : log.sim_truth) truth_times.insert(t.utime);
    for (const PoseEstimate& p : log.target_pose) pose_times.insert(p.utime);
    int64_t no_features = 0, no_truth = 0, no_pose = 0;
    // The last image may still be in flight when the recording stops.
    for (size_t i = 0; i + 1 < log.images.size(); ++i) {
      no_features += feature_times.count(log.images[i].utime) ? 0 : 1;
      no_truth += truth_times.count(log.images[i].utime) ? 0 : 1;
    }
    for (size_t i = 0; i + 1 < log.features.size(); ++i) {
      no_pose += pose_times.count(log.features[i].utime) ? 0 : 1;
    }
    if (log.channels.count(kImageFeaturesChannel)) r->channels[kImageFeaturesChannel].dropped = no_features;
    if (log.channels.count(kSimTruthChannel)) r->channels[kSimTruthChannel].dropped = no_truth;
    if (log.channels.count(kTargetPoseChannel)) r->channels[kTargetPoseChannel].dropped = no_pose;
  }
  if (!log.features.empty()) {
    std::vector<int64_t> seqs;
    for (const FeatureFrame& f : log.features) seqs.push_back(f.image_seq);
    std::sort(seqs.begin(), seqs.end());
    seqs.erase(std::unique(seqs.begin(), seqs.end()), seqs.end());
    for (size_t i = 1; i < seqs.size(); ++i) r->images_not_tracked += seqs[i] - seqs[i - 1] - 1;
  }
  const auto status = log.channels.find(kRobotStatusChannel);
  if (status != log.channels.end() && status->second.message_utime.size() > 2) {
    std::vector<int64_t> intervals;
    const std::vector<int64_t>& t = status->second.message_utime;
    for (size_t i = 1; i < t.size(); ++i) intervals.push_back(t[i] - t[i - 1]);
    std::vector<int64_t> sorted = intervals;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const int64_t median = sorted[sorted.size() / 2];
    int64_t long_gaps = 0;
    for (const int64_t dt : intervals) long_gaps += dt > 2 * median ? 1 : 0;
    r->channels[kRobotStatusChannel].dropped = long_gaps;
  }
}

}  // namespace

RunEvaluation EvaluateRun(const BusLog& log, const EvaluationOptions& options) {
  RunEvaluation r;
  r.start_utime = !log.images.empty()      ? static_cast<double>(log.images.front().utime)
                  : !log.sim_truth.empty() ? static_cast<double>(log.sim_truth.front().utime)
                                           : 0.0;
  EvaluateModel(log, options, &r);
  EvaluatePoseAndServo(log, options, &r);
  r.timeline = BuildStateTimeline(log.servo_status, log.target_model, r.start_utime);
  r.target_models_seen = !log.target_model.empty();
  // The command a pose produced is the first one carrying its utime while the controller
  // servoed on it; later ones with the same source (keep-alives while poses pause) and the
  // excitation's (a trajectory played at its own rate) are not reactions to an image.
  std::unordered_set<int64_t> servo_sources, seen_sources;
  for (const ServoStatus& status : log.servo_status) {
    if (status.mode == ServoMode::kServo || status.mode == ServoMode::kConverged) {
      servo_sources.insert(status.utime);
    }
  }
  // When each image reached the bus (the logger's receive time), by exposure utime.
  std::unordered_map<int64_t, int64_t> image_arrival;
  const auto images = log.channels.find(kCameraImageChannel);
  if (images != log.channels.end()) {
    for (size_t i = 0; i < log.images.size() && i < images->second.receive_utime.size(); ++i) {
      image_arrival[log.images[i].utime] = images->second.receive_utime[i];
    }
  }
  for (const RobotCommand& command : log.robot_command) {
    if (servo_sources.count(command.source_utime) &&
        seen_sources.insert(command.source_utime).second) {
      r.exposure_latency_ms.push_back(1e-3 *
                                      static_cast<double>(command.utime - command.source_utime));
      const auto arrival = image_arrival.find(command.source_utime);
      if (arrival != image_arrival.end()) {
        r.latency_ms.push_back(1e-3 * static_cast<double>(command.utime - arrival->second));
      }
    }
  }
  EvaluateChannels(log, &r);
  return r;
}

}  // namespace pbvs
