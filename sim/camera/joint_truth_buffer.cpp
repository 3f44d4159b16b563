#include "sim/camera/joint_truth_buffer.h"

#include "robot/joint_interpolation.h"

#include <algorithm>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>

namespace pbvs {

JointTruthBuffer::JointTruthBuffer(int num_joints, int64_t history_us, int64_t max_gap_us)
    : num_joints_(num_joints), history_us_(history_us), max_gap_us_(max_gap_us) {
  if (num_joints <= 0) {
    throw std::invalid_argument("JointTruthBuffer: expected num_joints > 0, received " +
                                std::to_string(num_joints));
  }
  if (history_us <= 0 || max_gap_us <= 0) {
    throw std::invalid_argument("JointTruthBuffer: expected history and max_gap > 0 us, "
                                "received " + std::to_string(history_us) + " and " +
                                std::to_string(max_gap_us));
  }
}

size_t JointTruthBuffer::LowerBound(int64_t utime) const {
  const auto it = std::lower_bound(
      samples_.begin(), samples_.end(), utime,
      [](const SimRobotTruth& sample, int64_t t) { return sample.utime < t; });
  return static_cast<size_t>(it - samples_.begin());
}

void JointTruthBuffer::Add(const SimRobotTruth& truth) {
  if (truth.position.size() != num_joints_) {
    throw std::invalid_argument("SIM_ROBOT_TRUTH: expected " + std::to_string(num_joints_) +
                                " joints (robot config), received " +
                                std::to_string(truth.position.size()));
  }
  if (!truth.position.allFinite()) {
    throw std::invalid_argument("SIM_ROBOT_TRUTH: expected finite joint angles");
  }
  if (truth.utime < 0) {
    throw std::invalid_argument("SIM_ROBOT_TRUTH: expected utime >= 0, received " +
                                std::to_string(truth.utime));
  }
  const size_t index = LowerBound(truth.utime);
  if (index < samples_.size() && samples_[index].utime == truth.utime) {
    samples_[index] = truth;
  } else {
    samples_.insert(samples_.begin() + static_cast<std::ptrdiff_t>(index), truth);
  }
  const int64_t keep_from = samples_.back().utime - history_us_;
  while (samples_.size() > 1 && samples_.front().utime < keep_from) samples_.pop_front();
}

bool JointTruthBuffer::Covers(int64_t utime) const {
  const size_t index = LowerBound(utime);
  if (index == samples_.size()) return false;
  if (samples_[index].utime == utime) return true;
  if (index == 0) return false;
  return samples_[index].utime - samples_[index - 1].utime <= max_gap_us_;
}

std::optional<Eigen::VectorXd> JointTruthBuffer::Interpolate(int64_t utime) const {
  if (!Covers(utime)) return std::nullopt;
  const size_t index = LowerBound(utime);
  const SimRobotTruth& after = samples_[index];
  if (after.utime == utime) return after.position;
  const SimRobotTruth& before = samples_[index - 1];
  // As the estimator interpolates its encoders (robot/joint_interpolation.h): the rendered
  // truth is the arm's smooth motion, not a straight line between 100 Hz samples.
  const JointRead none;
  const JointRead outer_before =
      index >= 2 ? JointRead{samples_[index - 2].utime, &samples_[index - 2].position} : none;
  const JointRead outer_after =
      index + 1 < samples_.size() ? JointRead{samples_[index + 1].utime, &samples_[index + 1].position}
                                  : none;
  return InterpolateJoints(outer_before, {before.utime, &before.position},
                           {after.utime, &after.position}, outer_after, utime);
}

std::string JointTruthBuffer::WhyNotCovered(int64_t utime) const {
  if (Covers(utime)) return "";
  std::ostringstream out;
  out << std::fixed << std::setprecision(1);
  if (samples_.empty()) {
    out << "no SIM_ROBOT_TRUTH received yet";
  } else if (newest_utime() < utime) {
    out << "the newest SIM_ROBOT_TRUTH is " << (utime - newest_utime()) * 1e-3
        << " ms older than the exposure";
  } else if (oldest_utime() > utime) {
    out << "the exposure is " << (oldest_utime() - utime) * 1e-3
        << " ms older than the SIM_ROBOT_TRUTH history";
  } else {
    const size_t index = LowerBound(utime);
    out << "the SIM_ROBOT_TRUTH samples around the exposure are "
        << (samples_[index].utime - samples_[index - 1].utime) * 1e-3 << " ms apart (max "
        << max_gap_us_ * 1e-3 << " ms)";
  }
  return out.str();
}

}  // namespace pbvs
