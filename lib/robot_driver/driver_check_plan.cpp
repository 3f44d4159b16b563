#include "robot_driver/driver_check_plan.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace pbvs {
namespace {

constexpr double kStaleFurther = 0.1;  // rad beyond the move target: visible if acted on
constexpr double kBeyondLimit = 0.5;   // rad beyond the joint limit in the clamp phase
constexpr double kInsideLimit = 0.05;  // rad the move and stale targets keep from a limit

int64_t Utime(double seconds) { return static_cast<int64_t>(std::llround(seconds * 1e6)); }

void Check(bool ok, const std::string& key, const std::string& expected, double received) {
  if (!ok) {
    std::ostringstream out;
    out << "DriverCheckOptions." << key << ": expected " << expected << ", received " << received;
    throw std::invalid_argument(out.str());
  }
}

}  // namespace

const char* ToString(CheckPhase phase) {
  switch (phase) {
    case CheckPhase::kWaitFirst: return "wait_first_status";
    case CheckPhase::kIdle: return "idle";
    case CheckPhase::kStartGuard: return "start_guard";
    case CheckPhase::kNan: return "nan";
    case CheckPhase::kWrongSize: return "wrong_size";
    case CheckPhase::kMove: return "move";
    case CheckPhase::kClamp: return "clamp";
    case CheckPhase::kBack: return "back";
    case CheckPhase::kStale: return "stale";
    case CheckPhase::kResume: return "resume";
    case CheckPhase::kSilence: return "silence";
    case CheckPhase::kSigint: return "sigint";
    case CheckPhase::kDone: return "done";
  }
  return "unknown";
}

void DriverCheckOptions::Validate() const {
  if (joints.empty()) {
    throw std::invalid_argument("DriverCheckOptions.joints: expected at least 1 joint, received 0");
  }
  auto positive = [](const std::string& key, double value) {
    Check(std::isfinite(value) && value > 0.0, key, "a value > 0", value);
  };
  positive("command_expiry_s", command_expiry_s);
  positive("command_rate_hz", command_rate_hz);
  positive("min_status_rate_hz", min_status_rate_hz);
  positive("max_stamp_age_s", max_stamp_age_s);
  positive("max_stamp_error_s", max_stamp_error_s);
  positive("health_period_s", health_period_s);
  positive("move_rad", move_rad);
  positive("startup_timeout_s", startup_timeout_s);
  positive("sigint_timeout_s", sigint_timeout_s);
  for (const auto& [key, value] :
       {std::pair<const char*, double>{"idle_s", idle_s}, {"guard_s", guard_s}, {"nan_s", nan_s},
        {"wrong_size_s", wrong_size_s}, {"move_s", move_s}, {"clamp_s", clamp_s},
        {"back_s", back_s}, {"stale_s", stale_s}, {"resume_s", resume_s},
        {"silence_s", silence_s}}) {
    positive(key, value);
  }
  Check(std::isfinite(hold_allowance_s) && hold_allowance_s >= 0.0, "hold_allowance_s",
        "a time >= 0 s", hold_allowance_s);
  Check(joint >= 0 && joint < static_cast<int>(joints.size()), "joint",
        "a joint index in [0, " + std::to_string(joints.size()) + ")", joint);
  Check(std::isfinite(stale_age_s) && stale_age_s > command_expiry_s, "stale_age_s",
        "an age above command_expiry_s", stale_age_s);
  // Fresh commands must come faster than the expiry, or the driver holds between them.
  Check(command_rate_hz * command_expiry_s > 1.0, "command_rate_hz",
        "more than one command per command_expiry_s", command_rate_hz);
  const DhJoint& j = joints[static_cast<size_t>(joint)];
  const double room = 0.5 * (j.max_position - j.min_position) - kInsideLimit;
  Check(move_rad + kStaleFurther < room, "move_rad",
        "a step that fits in half of joint '" + j.name + "''s range", move_rad);
}

DriverCheckPlan::DriverCheckPlan(const DriverCheckOptions& options, int64_t launch_utime)
    : options_(options) {
  options_.Validate();
  trace_.launch_utime = launch_utime;
  phase_start_utime_ = launch_utime;
  phase_end_utime_ = launch_utime + Utime(options_.startup_timeout_s);
}

void DriverCheckPlan::Enter(CheckPhase phase, int64_t now_utime) {
  phase_ = phase;
  phase_start_utime_ = now_utime;
  next_stream_utime_ = now_utime;
  sent_in_phase_ = 0;
  trace_.phase_starts.emplace_back(phase, now_utime);
  double duration = 0.0;
  switch (phase) {
    case CheckPhase::kIdle: duration = options_.idle_s; break;
    case CheckPhase::kStartGuard: duration = options_.guard_s; break;
    case CheckPhase::kNan: duration = options_.nan_s; break;
    case CheckPhase::kWrongSize: duration = options_.wrong_size_s; break;
    case CheckPhase::kMove: duration = options_.move_s; break;
    case CheckPhase::kClamp: duration = options_.clamp_s; break;
    case CheckPhase::kBack: duration = options_.back_s; break;
    case CheckPhase::kStale: duration = options_.stale_s; break;
    case CheckPhase::kResume: duration = options_.resume_s; break;
    case CheckPhase::kSilence: duration = options_.silence_s; break;
    case CheckPhase::kSigint: duration = options_.sigint_timeout_s; break;
    default: break;
  }
  phase_end_utime_ = now_utime + Utime(duration);
  std::ostringstream line;
  const double t = 1e-6 * static_cast<double>(now_utime - trace_.launch_utime);
  line.setf(std::ios::fixed);
  line.precision(2);
  line << "[" << t << " s] " << ToString(phase);
  const std::string& name = options_.joints[static_cast<size_t>(options_.joint)].name;
  switch (phase) {
    case CheckPhase::kIdle: line << ": no command, the driver must stay IDLE"; break;
    case CheckPhase::kStartGuard: line << ": a command stamped at the launch"; break;
    case CheckPhase::kNan: line << ": a command with a NaN angle"; break;
    case CheckPhase::kWrongSize: line << ": commands one joint short and one long"; break;
    case CheckPhase::kMove:
      line << ": joint '" << name << "' to " << trace_.move_target[options_.joint] << " rad";
      break;
    case CheckPhase::kClamp:
      line << ": joint '" << name << "' commanded beyond its limit, to "
           << trace_.clamp_target[options_.joint] << " rad";
      break;
    case CheckPhase::kBack: line << ": back to the move target"; break;
    case CheckPhase::kStale:
      line << ": commands " << options_.stale_age_s * 1e3 << " ms old (expiry "
           << options_.command_expiry_s * 1e3 << " ms)";
      break;
    case CheckPhase::kResume: line << ": fresh commands again"; break;
    case CheckPhase::kSilence: line << ": no command, the driver must HOLD"; break;
    case CheckPhase::kSigint: line << ": SIGINT, the driver must exit cleanly"; break;
    case CheckPhase::kDone: break;
    default: break;
  }
  progress_ += line.str() + "\n";
}

std::string DriverCheckPlan::TakeProgress() {
  std::string out;
  out.swap(progress_);
  return out;
}

void DriverCheckPlan::OnStatus(const RobotStatus& status, int64_t receipt_utime) {
  if (phase_ == CheckPhase::kDone) return;
  trace_.statuses.push_back({receipt_utime, phase_, status});
  if (phase_ != CheckPhase::kWaitFirst) return;
  const int n = static_cast<int>(options_.joints.size());
  if (status.joints.position.size() != n) {
    // The rules report it; nothing further can be commanded to a driver of another arm.
    Enter(CheckPhase::kDone, receipt_utime);
    return;
  }
  trace_.start_position = status.joints.position;
  const int j = options_.joint;
  const DhJoint& joint = options_.joints[static_cast<size_t>(j)];
  const double q0 = status.joints.position[j];
  const double centre = 0.5 * (joint.min_position + joint.max_position);
  const double dir = q0 <= centre ? 1.0 : -1.0;
  trace_.move_target = trace_.start_position;
  trace_.move_target[j] = q0 + dir * options_.move_rad;
  trace_.stale_target = trace_.move_target;
  trace_.stale_target[j] += dir * kStaleFurther;
  trace_.clamp_target = trace_.move_target;
  trace_.clamp_target[j] =
      dir > 0 ? joint.max_position + kBeyondLimit : joint.min_position - kBeyondLimit;
  Enter(CheckPhase::kIdle, receipt_utime);
}

void DriverCheckPlan::OnExit(const std::string& status, bool clean, int64_t now_utime) {
  if (trace_.exited) return;
  trace_.exited = true;
  trace_.exit_utime = now_utime;
  trace_.exit_phase = phase_;
  trace_.exit_status = status;
  trace_.exit_clean = clean;
  if (phase_ != CheckPhase::kDone) Enter(CheckPhase::kDone, now_utime);
}

robot_command_t DriverCheckPlan::Command(const Eigen::VectorXd& q, int64_t stamp_utime) const {
  robot_command_t message{};
  message.utime = stamp_utime;
  message.source_utime = stamp_utime;
  message.num_joints = static_cast<int32_t>(q.size());
  message.position.assign(q.data(), q.data() + q.size());
  message.velocity.assign(q.size(), 0.0);
  return message;
}

bool DriverCheckPlan::StreamDue(int64_t now_utime) {
  if (now_utime < next_stream_utime_) return false;
  const int64_t period = Utime(1.0 / options_.command_rate_hz);
  next_stream_utime_ += period;
  // After a stall of the check itself, resume the schedule from now rather than bursting.
  if (next_stream_utime_ < now_utime) next_stream_utime_ = now_utime + period;
  return true;
}

std::vector<robot_command_t> DriverCheckPlan::Advance(int64_t now_utime) {
  std::vector<robot_command_t> out;
  if (phase_ == CheckPhase::kDone) return out;
  if (now_utime >= phase_end_utime_) {
    switch (phase_) {
      case CheckPhase::kWaitFirst:  // never spoke
      case CheckPhase::kSigint:     // never exited: the main kills it
        Enter(CheckPhase::kDone, now_utime);
        return out;
      default:
        Enter(static_cast<CheckPhase>(static_cast<int>(phase_) + 1), now_utime);
    }
  }
  const int n = static_cast<int>(options_.joints.size());
  switch (phase_) {
    case CheckPhase::kStartGuard:
      if (sent_in_phase_ == 0) {
        Eigen::VectorXd q = trace_.start_position;
        q[options_.joint] = 0.5 * (q[options_.joint] + trace_.move_target[options_.joint]);
        out.push_back(Command(q, trace_.launch_utime));
      }
      break;
    case CheckPhase::kNan:
      if (sent_in_phase_ == 0) {
        robot_command_t message = Command(trace_.move_target, now_utime);
        message.position[static_cast<size_t>(options_.joint)] =
            std::numeric_limits<double>::quiet_NaN();
        out.push_back(message);
      }
      break;
    case CheckPhase::kWrongSize:
      if (sent_in_phase_ == 0 && n > 1) {
        out.push_back(Command(trace_.move_target.head(n - 1), now_utime));
      } else if (sent_in_phase_ == 1 &&
                 now_utime >= phase_start_utime_ + Utime(0.5 * options_.wrong_size_s)) {
        Eigen::VectorXd q(n + 1);
        q << trace_.move_target, 0.0;
        out.push_back(Command(q, now_utime));
      } else if (sent_in_phase_ == 0) {
        ++sent_in_phase_;  // one joint: nothing is one short
      }
      break;
    case CheckPhase::kMove:
    case CheckPhase::kBack:
    case CheckPhase::kResume:
      if (StreamDue(now_utime)) out.push_back(Command(trace_.move_target, now_utime));
      break;
    case CheckPhase::kClamp:
      if (StreamDue(now_utime)) out.push_back(Command(trace_.clamp_target, now_utime));
      break;
    case CheckPhase::kStale:
      if (StreamDue(now_utime)) {
        out.push_back(Command(trace_.stale_target, now_utime - Utime(options_.stale_age_s)));
      }
      break;
    default:
      break;
  }
  for (const robot_command_t& message : out) {
    trace_.commands.push_back({now_utime, phase_, message});
    ++sent_in_phase_;
  }
  return out;
}

}  // namespace pbvs
