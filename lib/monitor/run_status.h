#pragma once
// The run at a glance, for the launcher's live status line and its status file: what the
// controller does and why, what the estimator says, how far the model is, how fresh the pose
// is, how long an image takes to become a command, and what the processes refused or never
// received. Fed the bus's messages as the library's types (lcm_bridge/bus_types.h) by
// StatusBus; free of LCM and the clock (now_utime is the caller's).

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "bus/process_health.h"
#include "lcm_bridge/bus_types.h"

namespace pbvs {

struct RunStatusOptions {
  // s; a channel silent this long is shown as silent: twice the slowest period that matters
  // (PBVS_HEALTH, 1 s), so one late message is not reported as a stop.
  double silent_after_s = 2.0;
  void Validate() const;
};

// What the status line shows at one instant; unset = nothing received yet (or silent).
struct RunStatusSnapshot {
  double elapsed_s = 0.0;                // s since the run's start
  std::optional<double> duration_s;      // s, the run's planned length, if any
  std::optional<ServoMode> mode;         // PBVS_STATUS
  ServoReason reason = ServoReason::kNone;
  std::string reason_text;               // the controller's message
  double error_translation_m = 0.0;      // |t| of the PBVS error
  std::optional<PoseEstimateStatus> estimator;  // TARGET_POSE
  int features_used = 0;
  std::optional<double> pose_age_s;      // now - the latest pose's exposure
  std::optional<double> model_std_max_m; // TARGET_MODEL, max over the coordinates
  bool model_converged = false;
  int model_updates = 0;
  int model_skips = 0;
  // TARGET_MODEL's innovation fit (px, 0 unknown) and whether it withholds convergence.
  double model_fit_px = 0.0;
  bool model_withheld = false;
  std::optional<double> latency_s;       // the largest image-to-command delay since the last
                                         // snapshot (ROBOT_COMMAND utime - source_utime)
  int64_t refused = 0;                   // messages the processes' gates refused, summed
  int64_t missed_images = 0;             // images the tracker never received
  std::string alert;                     // the latest FAULT/WARNING a process published
  std::vector<std::string> silent;       // channels once heard and silent for silent_after_s
};

class RunStatus {
 public:
  RunStatus(const RunStatusOptions& options, int64_t start_utime,
            std::optional<double> duration_s);

  void OnServoStatus(const ServoStatus& status, int64_t now_utime);
  void OnPose(const PoseEstimate& pose, int64_t now_utime);
  void OnModel(const ModelEstimate& model, int64_t now_utime);
  void OnCommand(const RobotCommand& command, int64_t now_utime);
  void OnHealth(const ProcessHealth& health, int64_t now_utime);

  // The status at now_utime; starts a new window for the latency maximum.
  RunStatusSnapshot Take(int64_t now_utime);

 private:
  void Heard(const std::string& channel, int64_t now_utime) { last_heard_[channel] = now_utime; }

  RunStatusOptions options_;
  int64_t start_utime_;
  std::optional<double> duration_s_;
  std::optional<ServoStatus> servo_;
  std::optional<PoseEstimate> pose_;
  std::optional<ModelEstimate> model_;
  std::optional<double> window_latency_s_;
  std::optional<double> last_latency_s_;
  std::map<std::string, ProcessHealth> health_;  // latest report per process and pid
  std::string alert_;
  std::map<std::string, int64_t> last_heard_;
};

// One line: "t 12.3/60 s | SERVO | est TRACKING 5 feat, pose age 35 ms | model std 0.12 mm
// converged (42 updates) | img->cmd 38 ms | refused 0, images missed 0", then the
// controller's reason and any alert or silence.
std::string FormatStatusLine(const RunStatusSnapshot& s);
// The same as one JSON object (numbers in SI units, null for what is not known yet).
std::string StatusJson(const RunStatusSnapshot& s);

}  // namespace pbvs
