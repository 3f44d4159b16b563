// pbvs_track_continuity: reads recorded LCM logs (each with IMAGE_FEATURES,
// FEATURE_PREDICTION, TARGET_POSE and the SIM_* truth) and prints one Markdown table row per
// log: how often the tracker lost and found its features again, how far the estimator's
// feature predictions were from the measurements (the margin of the search windows), the
// pose error against the simulator's truth and how hard the arm moved.

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "config/command_line.h"
#include "runtime/process.h"
#include "evaluation/bus_log.h"
#include "evaluation/joint_motion.h"
#include "evaluation/pose_error_stats.h"
#include "evaluation/sensor_metrics.h"
#include "evaluation/track_continuity.h"

namespace {

constexpr const char* kUsage = R"(usage: pbvs_track_continuity [options] [NAME=]LOG...

One row per log (NAME, else the path). Tracking counts and joint peaks start --from s after
the first image (tracking: at the first frame from then on with every feature found); pose
errors are over TRACKING poses from --pose-after s after the first image.

options:
  --from S         start of the tracking and joint-motion window, s (default 0)
  --pose-after S   start of the pose-error window, s after the first image (default 10)
  --json FILE      write the figures as JSON (one object per log)
  --help
)";

int MaxIndex(const Eigen::VectorXd& v) {
  Eigen::Index i = 0;
  if (v.size() > 0) v.maxCoeff(&i);
  return static_cast<int>(i);
}

int Run(const pbvs::CommandLine& cli) {
  const double from = cli.GetDouble("from", 0.0, 0.0);
  const double pose_after = cli.GetDouble("pose-after", 10.0, 0.0);
  std::cout << std::fixed
            << "| run | frames | frames with a feature missing | losses | reacquisitions | "
               "label swaps | prediction error px (mean / p95 / max) | outside window "
               "(max fraction) | pose error RMS (max) | LOST poses | peak joint speed, "
               "acceleration |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::ostringstream json;
  json << std::setprecision(8) << "[";
  for (size_t i = 0; i < cli.positional().size(); ++i) {
    const std::string& arg = cli.positional()[i];
    const size_t equals = arg.find('=');
    const std::string name = equals == std::string::npos ? arg : arg.substr(0, equals);
    const std::string path = equals == std::string::npos ? arg : arg.substr(equals + 1);
    const pbvs::BusLog log = pbvs::ReadBusLog(path);
    const int64_t start = log.images.empty() ? 0 : log.images.front().utime;
    const int64_t from_utime = start + static_cast<int64_t>(std::llround(from * 1e6));
    const pbvs::TrackContinuity tracks =
        pbvs::EvaluateTrackContinuity(log.features, log.predictions, from_utime);
    const int width = log.images.empty() ? 640 : log.images.front().width;
    const int height = log.images.empty() ? 480 : log.images.front().height;
    std::vector<pbvs::FeatureFrame> counted;
    for (const pbvs::FeatureFrame& f : log.features) {
      if (f.utime >= from_utime) counted.push_back(f);
    }
    const pbvs::TrackingAccuracy accuracy =
        pbvs::EvaluateTracking(counted, log.sim_truth, width, height);
    const pbvs::PoseErrorStats pose = pbvs::EvaluatePoseErrors(log, pose_after);
    std::vector<pbvs::SimRobotTruth> moving;
    for (const pbvs::SimRobotTruth& t : log.robot_truth) {
      if (t.utime >= from_utime) moving.push_back(t);
    }
    const pbvs::JointMotionPeaks motion = pbvs::EvaluateJointMotion(moving);
    const double peak_speed = motion.samples > 0 ? motion.max_speed.maxCoeff() : 0.0;
    const double peak_acceleration =
        motion.samples > 0 ? motion.max_acceleration.maxCoeff() : 0.0;
    const pbvs::SampleStatistics& error = tracks.prediction_error_px;
    std::cout << std::setprecision(2) << "| " << name << " | " << tracks.frames << " | "
              << tracks.frames_with_missing << " | " << tracks.losses << " | "
              << tracks.reacquisitions << " | " << accuracy.label_swaps << " | " << error.mean
              << " / " << error.p95 << " / " << error.max << " | " << tracks.outside_window
              << " of " << tracks.window_fraction.count << " (" << tracks.window_fraction.max
              << ") | " << 1e3 * pose.translation_rms_m << " mm (" << 1e3 * pose.translation_max_m
              << "), " << pose.rotation_rms_rad * 180.0 / M_PI << " deg ("
              << pose.rotation_max_rad * 180.0 / M_PI << ") | " << pose.lost << " | "
              << peak_speed << " rad/s (joint " << MaxIndex(motion.max_speed) << "), "
              << peak_acceleration << " rad/s^2 (joint " << MaxIndex(motion.max_acceleration)
              << ") |\n";
    json << (i == 0 ? "" : ",") << "\n  {\"name\": \"" << name << "\", \"log\": \"" << path
         << "\", \"frames\": " << tracks.frames
         << ", \"frames_with_missing\": " << tracks.frames_with_missing
         << ", \"missing\": " << tracks.missing << ", \"losses\": " << tracks.losses
         << ", \"reacquisitions\": " << tracks.reacquisitions
         << ", \"label_swaps\": " << accuracy.label_swaps
         << ", \"frames_predicted\": " << tracks.frames_predicted
         << ", \"prediction_error_px\": {\"mean\": " << error.mean << ", \"p95\": " << error.p95
         << ", \"max\": " << error.max << ", \"count\": " << error.count << "}"
         << ", \"outside_window\": " << tracks.outside_window
         << ", \"window_fraction_max\": " << tracks.window_fraction.max
         << ", \"predicted_lost\": " << tracks.predicted_lost
         << ", \"pose\": {\"compared\": " << pose.compared << ", \"lost\": " << pose.lost
         << ", \"initialising\": " << pose.initialising
         << ", \"translation_rms_m\": " << pose.translation_rms_m
         << ", \"translation_max_m\": " << pose.translation_max_m
         << ", \"rotation_rms_rad\": " << pose.rotation_rms_rad
         << ", \"rotation_max_rad\": " << pose.rotation_max_rad << "}"
         << ", \"peak_joint_speed_rad_s\": " << peak_speed
         << ", \"peak_joint_acceleration_rad_s2\": " << peak_acceleration << "}";
  }
  json << "\n]\n";
  if (cli.Has("json")) {
    std::ofstream out(cli.Get("json", ""));
    if (!out) throw std::runtime_error("cannot write '" + cli.Get("json", "") + "'");
    out << json.str();
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ToolSpec spec{"pbvs_track_continuity", kUsage, {"from", "pose-after", "json"}, {}, 1, pbvs::kAnyCount, "at least one log file"};
  return pbvs::RunTool(spec, argc, argv, Run);
}
