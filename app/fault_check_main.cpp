// pbvs_fault_check: reads a run recorded while a process was killed (the estimator, say)
// and checks how the rest reacted: the time from the last TARGET_POSE on the bus to the
// controller's first HOLD after it, the arm's braking, and its true joint motion while it
// then holds.

#include <cmath>
#include <iomanip>
#include <iostream>

#include "config/command_line.h"
#include "runtime/process.h"
#include "evaluation/bus_log.h"
#include "lcm_bridge/channels.h"

namespace {

constexpr const char* kUsage =
    R"(usage: pbvs_fault_check LOG [--max-hold-delay-ms MS] [--max-joint-motion RAD]

Fails (exit 1) if the controller's first PBVS_STATUS in HOLD after the last TARGET_POSE
arrives later than MS (default 250) after it, or if, once the arm has braked to a stop after
that HOLD, any true joint (SIM_ROBOT_TRUTH) moves more than RAD (default 0.001) until the
end of the log (which must go on for at least 0.5 s). The braking distance is reported.
)";

int Run(const pbvs::CommandLine& cli) {
  const double max_delay_ms = cli.GetDouble("max-hold-delay-ms", 250.0, 0.0);
  const double max_motion = cli.GetDouble("max-joint-motion", 0.001, 0.0);
  const pbvs::BusLog log = pbvs::ReadBusLog(cli.positional()[0]);
  const auto& poses = log.channels.find(pbvs::kTargetPoseChannel);
  const auto& statuses = log.channels.find(pbvs::kServoStatusChannel);
  const auto& truths = log.channels.find(pbvs::kSimRobotTruthChannel);
  if (poses == log.channels.end() || statuses == log.channels.end() ||
      truths == log.channels.end()) {
    throw std::runtime_error("expected TARGET_POSE, PBVS_STATUS and SIM_ROBOT_TRUTH in the log");
  }
  // receive_utime holds the valid messages only, in step with the decoded vectors.
  if (poses->second.receive_utime.empty() || log.servo_status.empty() ||
      log.robot_truth.empty() ||
      statuses->second.receive_utime.size() != log.servo_status.size() ||
      truths->second.receive_utime.size() != log.robot_truth.size()) {
    throw std::runtime_error(
        "expected valid TARGET_POSE, PBVS_STATUS and SIM_ROBOT_TRUTH messages in the log, "
        "received " + std::to_string(poses->second.receive_utime.size()) + ", " +
        std::to_string(log.servo_status.size()) + " and " +
        std::to_string(log.robot_truth.size()));
  }
  const int64_t last_pose = poses->second.receive_utime.back();
  int64_t hold = -1;
  for (size_t i = 0; i < log.servo_status.size(); ++i) {
    if (statuses->second.receive_utime[i] > last_pose &&
        log.servo_status[i].mode == pbvs::ServoMode::kHold) {
      hold = statuses->second.receive_utime[i];
      break;
    }
  }
  if (hold < 0) {
    std::cout << "FAIL: no HOLD after the last TARGET_POSE\n";
    return 1;
  }
  const double delay_ms = 1e-3 * static_cast<double>(hold - last_pose);
  // From the HOLD the arm brakes (the servo's acceleration limit), then stands: the hold is
  // judged from the first truth sample at which every joint moves slower than kStopSpeed.
  constexpr double kStopSpeed = 1e-3;  // rad/s
  const std::vector<int64_t>& t = truths->second.receive_utime;
  size_t first = 0;
  while (first < log.robot_truth.size() && t[first] < hold) ++first;
  size_t stop = first;
  while (stop + 1 < log.robot_truth.size()) {
    const double dt =
        1e-6 * static_cast<double>(log.robot_truth[stop + 1].utime - log.robot_truth[stop].utime);
    const double speed = (log.robot_truth[stop + 1].position - log.robot_truth[stop].position)
                             .cwiseAbs()
                             .maxCoeff() /
                         std::max(dt, 1e-6);
    if (speed < kStopSpeed) break;
    ++stop;
  }
  if (first >= log.robot_truth.size() || stop + 1 >= log.robot_truth.size()) {
    std::cout << "FAIL: the recording ends before the arm stopped after the HOLD\n";
    return 1;
  }
  const Eigen::VectorXd q_hold = log.robot_truth[first].position;
  const Eigen::VectorXd q_stop = log.robot_truth[stop].position;
  double motion = 0.0;
  for (size_t i = stop; i < log.robot_truth.size(); ++i) {
    motion = std::max(motion, (log.robot_truth[i].position - q_stop).cwiseAbs().maxCoeff());
  }
  const double braking = (q_stop - q_hold).cwiseAbs().maxCoeff();
  const double braking_s = 1e-6 * static_cast<double>(t[stop] - t[first]);
  const double standing_s = 1e-6 * static_cast<double>(t.back() - t[stop]);
  std::cout << std::fixed << std::setprecision(3)
            << "last TARGET_POSE -> first HOLD: " << delay_ms << " ms (limit " << max_delay_ms
            << " ms)\n"
            << "braking after the HOLD: " << 1e3 * braking << " mrad in " << braking_s << " s\n"
            << "true joint motion while holding: " << 1e3 * motion << " mrad over " << standing_s
            << " s (limit " << 1e3 * max_motion << " mrad)\n";
  const bool ok = delay_ms <= max_delay_ms && motion <= max_motion && standing_s >= 0.5;
  std::cout << (ok ? "fault check passed\n" : "fault check FAILED\n");
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ToolSpec spec{"pbvs_fault_check", kUsage, {"max-hold-delay-ms", "max-joint-motion"}, {}, 1, 1, "one log"};
  return pbvs::RunTool(spec, argc, argv, Run);
}
