#include "evaluation/run_checks.h"

#include <algorithm>
#include <iomanip>
#include <map>
#include <sstream>

#include "lcm_bridge/bus_names.h"
#include "lcm_bridge/channels.h"

namespace pbvs {
namespace {

const std::vector<int64_t>& ReceiveTimes(const BusLog& log, const std::string& channel) {
  static const std::vector<int64_t> none;
  const auto it = log.channels.find(channel);
  return it == log.channels.end() ? none : it->second.receive_utime;
}

std::string At(int64_t utime, int64_t origin) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3) << 1e-6 * static_cast<double>(utime - origin) << " s";
  return out.str();
}

}  // namespace

std::optional<double> MaxJointMotion(const BusLog& log, int64_t from_utime, int64_t to_utime) {
  const std::vector<int64_t>& t = ReceiveTimes(log, kSimRobotTruthChannel);
  std::optional<Eigen::VectorXd> start;
  double motion = 0.0;
  for (std::size_t i = 0; i < t.size() && i < log.robot_truth.size(); ++i) {
    if (t[i] < from_utime || t[i] > to_utime) continue;
    const Eigen::VectorXd& q = log.robot_truth[i].position;
    if (!start) start = q;
    if (q.size() == start->size()) motion = std::max(motion, (q - *start).cwiseAbs().maxCoeff());
  }
  if (!start) return std::nullopt;
  return motion;
}

std::optional<int64_t> FirstFaultFlag(const BusLog& log, int flags, int64_t from_utime) {
  const std::vector<int64_t>& t = ReceiveTimes(log, kRobotStatusChannel);
  for (std::size_t i = 0; i < t.size() && i < log.robot_status.size(); ++i) {
    if (t[i] >= from_utime && (log.robot_status[i].fault_flags & flags) != 0) return t[i];
  }
  return std::nullopt;
}

ServoSafety CheckServoSafety(const BusLog& log, int min_features) {
  ServoSafety safety;
  const std::vector<int64_t>& status_t = ReceiveTimes(log, kServoStatusChannel);
  const std::vector<int64_t>& pose_t = ReceiveTimes(log, kTargetPoseChannel);
  const std::vector<int64_t>& model_t = ReceiveTimes(log, kTargetModelChannel);
  const int64_t origin = status_t.empty() ? 0 : status_t.front();
  // Each pose with what was known of its model version when it arrived: the estimator
  // publishes a new version's TARGET_MODEL before the first pose made with it.
  struct Judged {
    int features = 0;
    int version = 0;
    std::optional<bool> converged;  // nullopt: that version's TARGET_MODEL not seen yet
  };
  std::map<int64_t, Judged> poses;  // by pose utime (the exposure), which PBVS_STATUS cites
  std::map<int, bool> converged_by_version;
  std::size_t model = 0;
  for (std::size_t p = 0; p < pose_t.size() && p < log.target_pose.size(); ++p) {
    while (model < model_t.size() && model < log.target_model.size() && model_t[model] <= pose_t[p]) {
      const ModelEstimate& m = log.target_model[model++];
      converged_by_version[m.model_version] = m.converged;
    }
    const PoseEstimate& pose = log.target_pose[p];
    Judged judged{pose.num_features_used, pose.model_version, std::nullopt};
    const auto version = converged_by_version.find(pose.model_version);
    if (version != converged_by_version.end()) judged.converged = version->second;
    poses[pose.utime] = judged;
  }
  for (std::size_t i = 0; i < status_t.size() && i < log.servo_status.size(); ++i) {
    const ServoStatus& status = log.servo_status[i];
    if (status.mode != ServoMode::kServo && status.mode != ServoMode::kConverged) continue;
    ++safety.servo_statuses;
    // The pose the controller acted on (ServoStatus.utime is its utime).
    const auto acted_on = poses.find(status.utime);
    if (acted_on == poses.end()) continue;  // a pose the log lost: nothing to judge
    const Judged& pose = acted_on->second;
    std::string violation;
    if (pose.features < min_features) {
      ++safety.on_too_few_features;
      violation = "pose from " + std::to_string(pose.features) + " features";
    }
    if (!pose.converged.value_or(false)) {
      ++safety.on_unconverged_model;
      violation += (violation.empty() ? "" : ", ") + std::string("model v") +
                   std::to_string(pose.version) +
                   (pose.converged ? " not converged" : " never published before it");
    }
    if (!violation.empty() && safety.first_violation.empty()) {
      safety.first_violation =
          At(status_t[i], origin) + ": " + ToString(status.mode) + " on a " + violation;
    }
  }
  return safety;
}

ModeHistory DescribeModes(const BusLog& log) {
  ModeHistory history;
  const std::vector<int64_t>& t = ReceiveTimes(log, kServoStatusChannel);
  if (log.servo_status.empty() || t.empty()) return history;
  std::ostringstream changes;
  bool servoed = false;
  ServoMode previous = log.servo_status.front().mode;
  for (std::size_t i = 1; i < log.servo_status.size() && i < t.size(); ++i) {
    const ServoMode mode = log.servo_status[i].mode;
    if (mode == previous) continue;
    changes << At(t[i], t.front()) << ": " << ToString(previous) << " -> " << ToString(mode)
            << " (" << log.servo_status[i].message << ")\n";
    if (mode == ServoMode::kHold) ++history.holds;
    if (mode == ServoMode::kExcite && servoed) ++history.excites_after_servo;
    if (mode == ServoMode::kServo) servoed = true;
    previous = mode;
  }
  history.changes = changes.str();
  return history;
}

}  // namespace pbvs
