#pragma once
// A short history of the robot sim's true joint angles (SIM_ROBOT_TRUTH), so the camera can
// take q at its exposure time: interpolated between the two samples that bracket it (the
// cubic through them and their neighbours, robot/joint_interpolation.h, as the estimator does).
// A time is "covered" only if such samples exist and lie at most max_gap apart; the camera
// sim never extrapolates.

#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "lcm_bridge/bus_types.h"

namespace pbvs {

class JointTruthBuffer {
 public:
  // num_joints > 0; history_us: samples older than the newest minus this are dropped;
  // max_gap_us: the widest bracket that still counts as covering a time. Both > 0.
  JointTruthBuffer(int num_joints, int64_t history_us, int64_t max_gap_us);

  // Inserts in time order (late arrivals too); a sample at an existing utime replaces it.
  // Throws std::invalid_argument for the wrong joint count, a non-finite angle or a negative
  // utime.
  void Add(const SimRobotTruth& truth);

  bool Covers(int64_t utime) const;
  // q(utime) by linear interpolation, or nullopt if the time is not covered.
  std::optional<Eigen::VectorXd> Interpolate(int64_t utime) const;
  // Why utime is not covered, for the log ("" if it is), e.g. "the newest SIM_ROBOT_TRUTH is
  // 35.0 ms older than the exposure".
  std::string WhyNotCovered(int64_t utime) const;

  bool empty() const { return samples_.empty(); }
  size_t size() const { return samples_.size(); }
  // utime of the oldest / newest sample; 0 if empty.
  int64_t oldest_utime() const { return samples_.empty() ? 0 : samples_.front().utime; }
  int64_t newest_utime() const { return samples_.empty() ? 0 : samples_.back().utime; }

 private:
  // Index of the first sample with utime >= t (samples_.size() if none).
  size_t LowerBound(int64_t utime) const;

  int num_joints_;
  int64_t history_us_;
  int64_t max_gap_us_;
  std::deque<SimRobotTruth> samples_;  // strictly increasing utime
};

}  // namespace pbvs
