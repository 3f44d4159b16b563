#include "monitor/run_status.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "lcm_bridge/bus_names.h"
#include "lcm_bridge/channels.h"
#include "metrics/json_format.h"

namespace pbvs {
namespace {

constexpr double kSecondsPerUtime = 1e-6;
constexpr size_t kMaxProcesses = 64;

std::string Fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

std::string OptionalJson(const std::optional<double>& value) {
  return value ? Json(*value) : "null";
}

}  // namespace

void RunStatusOptions::Validate() const {
  if (!(std::isfinite(silent_after_s) && silent_after_s > 0.0)) {
    throw std::invalid_argument("RunStatusOptions.silent_after_s: expected a time > 0 s, received " +
                                std::to_string(silent_after_s));
  }
}

RunStatus::RunStatus(const RunStatusOptions& options, int64_t start_utime,
                     std::optional<double> duration_s)
    : options_(options), start_utime_(start_utime), duration_s_(duration_s) {
  options_.Validate();
}

void RunStatus::OnServoStatus(const ServoStatus& status, int64_t now_utime) {
  servo_ = status;
  Heard(kServoStatusChannel, now_utime);
}

void RunStatus::OnPose(const PoseEstimate& pose, int64_t now_utime) {
  pose_ = pose;
  Heard(kTargetPoseChannel, now_utime);
}

void RunStatus::OnModel(const ModelEstimate& model, int64_t now_utime) {
  model_ = model;
  Heard(kTargetModelChannel, now_utime);
}

void RunStatus::OnCommand(const RobotCommand& command, int64_t now_utime) {
  Heard(kRobotCommandChannel, now_utime);
  if (command.source_utime <= 0) return;  // computed from nothing measured (a hold)
  const double latency = static_cast<double>(command.utime - command.source_utime) *
                         kSecondsPerUtime;
  window_latency_s_ = std::max(window_latency_s_.value_or(latency), latency);
  last_latency_s_ = latency;
}

void RunStatus::OnHealth(const ProcessHealth& health, int64_t now_utime) {
  Heard(kHealthChannel, now_utime);
  const std::string who = health.process + " " + std::to_string(health.pid);
  // Bounded: a run has a dozen processes; restarts beyond the bound are not summed.
  if (health_.size() < kMaxProcesses || health_.count(who) > 0) health_[who] = health;
  if (health.note.rfind("FAULT:", 0) == 0 || health.note.rfind("WARNING:", 0) == 0) {
    alert_ = health.process + ": " + health.note;
  }
}

RunStatusSnapshot RunStatus::Take(int64_t now_utime) {
  RunStatusSnapshot s;
  s.elapsed_s = static_cast<double>(now_utime - start_utime_) * kSecondsPerUtime;
  s.duration_s = duration_s_;
  if (servo_) {
    s.mode = servo_->mode;
    s.reason = servo_->reason;
    s.reason_text = servo_->message;
    s.error_translation_m = servo_->error_translation_norm;
  }
  if (pose_) {
    s.estimator = pose_->status;
    s.features_used = pose_->num_features_used;
    s.pose_age_s = static_cast<double>(now_utime - pose_->utime) * kSecondsPerUtime;
  }
  if (model_) {
    s.model_std_max_m = model_->std_O.size() > 0 ? model_->std_O.maxCoeff() : 0.0;
    s.model_converged = model_->converged;
    s.model_updates = model_->update_count;
    s.model_skips =
        model_->skips_feature_missing + model_->skips_low_parallax + model_->skips_degenerate;
    s.model_fit_px = model_->innovation_fit_px;
    s.model_withheld = !model_->consistency_warning.empty();
  }
  // A window without commands shows the last one's delay (a hold publishes none).
  s.latency_s = window_latency_s_ ? window_latency_s_ : last_latency_s_;
  window_latency_s_.reset();
  for (const auto& [who, health] : health_) {
    for (const auto& [channel, counters] : health.inputs) s.refused += counters.refused();
    s.missed_images += MissedImagesFromNote(health.note);
  }
  s.alert = alert_;
  const int64_t silent_utime = static_cast<int64_t>(options_.silent_after_s * 1e6);
  for (const auto& [channel, heard] : last_heard_) {
    if (now_utime - heard > silent_utime) s.silent.push_back(channel);
  }
  return s;
}

std::string FormatStatusLine(const RunStatusSnapshot& s) {
  std::ostringstream line;
  line << "t " << Fixed(s.elapsed_s, 1);
  if (s.duration_s) line << "/" << Fixed(*s.duration_s, 0);
  line << " s | " << (s.mode ? ToString(*s.mode) : "no PBVS_STATUS");
  if (s.mode && *s.mode == ServoMode::kServo) {
    line << " err " << Fixed(s.error_translation_m * 1e3, 1) << " mm";
  }
  line << " | est ";
  if (s.estimator) {
    line << ToString(*s.estimator) << " " << s.features_used << " feat, pose age "
         << Fixed(*s.pose_age_s * 1e3, 0) << " ms";
  } else {
    line << "no TARGET_POSE";
  }
  line << " | model ";
  if (s.model_std_max_m) {
    line << "std " << Fixed(*s.model_std_max_m * 1e3, 2) << " mm"
         << (s.model_converged ? " converged" : "") << " (" << s.model_updates << " updates, "
         << s.model_skips << " skips)";
    if (s.model_withheld) {
      line << " withheld: innovations fit " << Fixed(s.model_fit_px, 2)
           << " px (X_EC, intrinsics or tracker noise?)";
    }
  } else {
    line << "none yet";
  }
  line << " | img->cmd " << (s.latency_s ? Fixed(*s.latency_s * 1e3, 0) + " ms" : "-")
       << " | refused " << s.refused << ", images missed " << s.missed_images;
  if (s.mode && s.reason != ServoReason::kNone) {
    line << " | " << ToString(s.reason) << (s.reason_text.empty() ? "" : ": " + s.reason_text);
  }
  if (!s.silent.empty()) {
    line << " | silent:";
    for (const std::string& channel : s.silent) line << " " << channel;
  }
  if (!s.alert.empty()) line << " | " << s.alert;
  return line.str();
}

std::string StatusJson(const RunStatusSnapshot& s) {
  std::ostringstream json;
  json << "{\"elapsed_s\": " << Json(s.elapsed_s) << ", \"duration_s\": "
       << OptionalJson(s.duration_s) << ", \"controller\": {\"mode\": "
       << (s.mode ? JsonString(ToString(*s.mode)) : "null")
       << ", \"reason\": " << JsonString(ToString(s.reason))
       << ", \"message\": " << JsonString(s.reason_text)
       << ", \"error_translation_m\": " << Json(s.error_translation_m) << "}"
       << ", \"estimator\": {\"status\": "
       << (s.estimator ? JsonString(ToString(*s.estimator)) : "null")
       << ", \"features_used\": " << s.features_used
       << ", \"pose_age_s\": " << OptionalJson(s.pose_age_s) << "}"
       << ", \"model\": {\"std_max_m\": " << OptionalJson(s.model_std_max_m)
       << ", \"converged\": " << (s.model_converged ? "true" : "false")
       << ", \"updates\": " << s.model_updates << ", \"skips\": " << s.model_skips
       << ", \"innovation_fit_px\": " << Json(s.model_fit_px)
       << ", \"withheld\": " << (s.model_withheld ? "true" : "false") << "}"
       << ", \"image_to_command_s\": " << OptionalJson(s.latency_s)
       << ", \"refused\": " << s.refused << ", \"missed_images\": " << s.missed_images
       << ", \"alert\": " << JsonString(s.alert) << ", \"silent\": [";
  for (size_t i = 0; i < s.silent.size(); ++i) json << (i ? ", " : "") << JsonString(s.silent[i]);
  json << "]}";
  return json.str();
}

}  // namespace pbvs
