#pragma once
// A closed-loop run, recorded by lcm-logger, compared with the simulator's truth: model
// errors per coordinate (the paper's table layout) and against time, pose errors against
// time, time to converge, the servo's true final error, image-to-command latency, and per
// channel rates and drops.

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "evaluation/bus_log.h"
#include "evaluation/state_timeline.h"
#include "geometry/pose.h"

namespace pbvs {

struct EvaluationOptions {
  double converge_rms = 0.001;                 // m: model "converged" once its RMS stays below
  double servo_translation_tolerance = 0.001;  // m: true final error called converged
  double servo_rotation_tolerance = 0.5 * M_PI / 180.0;  // rad
};

struct ChannelSummary {
  int64_t count = 0;
  int64_t invalid = 0;
  double rate_hz = 0.0;
  int64_t dropped = 0;  // see EvaluateRun
};

struct RunEvaluation {
  double start_utime = 0;  // us; t = 0 of every series (first image)
  std::vector<std::string> coordinate_names;
  // The model, from each TARGET_MODEL against SIM_TRUTH's model.
  std::vector<double> model_t;                // s
  std::vector<Eigen::VectorXd> model_errors;  // |error| per coordinate (m)
  std::vector<double> model_rms;              // m
  double time_to_converge = -1.0;             // s, -1 if never
  // The pose, from each TARGET_POSE against SIM_TRUTH of the same image.
  std::vector<double> pose_t;
  std::vector<PoseVector> pose_errors;  // |error| per axis (m, rad)
  // The servo: true X_EO against the controller's desired X_EO*.
  std::vector<double> servo_t;
  std::vector<double> servo_translation_error;  // m
  std::vector<double> servo_rotation_error;     // rad
  std::vector<int> servo_mode;                  // ServoMode of the latest PBVS_STATUS
  bool servo_converged = false;  // controller said CONVERGED and the true error is within tolerance
  bool controller_converged = false;            // controller reached CONVERGED
  double servo_final_translation_error = -1.0;  // m, -1 without a servo
  double servo_final_rotation_error = -1.0;     // rad
  // From every PBVS_STATUS: when CONVERGED came first (s since start_utime, -1 if never), and
  // the mode, reason (ServoReason name) and message of the last one ("" if none).
  double time_to_controller_converged = -1.0;
  std::string final_servo_mode;
  std::string final_servo_reason;
  std::string final_servo_message;
  // Latency of the first command the controller produced from an image while servoing
  // (SERVO or CONVERGED), to its publish time: from the image's arrival on the bus (the
  // processing chain: tracker, estimator, controller), and from its exposure
  // (command.source_utime; adds the camera's own exposure-to-publish time).
  std::vector<double> latency_ms;
  std::vector<double> exposure_latency_ms;
  std::map<std::string, ChannelSummary> channels;
  // Images without a recorded IMAGE_FEATURES frame: gaps in the recorded frames' image_seq
  // (the tracker publishes one frame per image it receives), whether the recording has the
  // images or not. An image the loop lost counts, and so does a frame the recorder missed; the
  // processes' own counts tell the two apart (the tracker's "images never received").
  // CAMERA_IMAGE's dropped counts the images missing from the recording itself.
  int64_t images_not_tracked = 0;
  // The controller's states, HOLDs and the model EKF's activity (evaluation/state_timeline.h).
  StateTimeline timeline;
  bool target_models_seen = false;  // the log has TARGET_MODEL messages
};

// Drops per channel: CAMERA_IMAGE, gaps in the image sequence numbers; IMAGE_FEATURES and
// SIM_TRUTH, images without one; TARGET_POSE, feature frames without a pose; ROBOT_STATUS,
// intervals longer than twice the median interval.
RunEvaluation EvaluateRun(const BusLog& log, const EvaluationOptions& options = {});

}  // namespace pbvs
