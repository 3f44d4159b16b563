#pragma once
// A short history of measured joint positions (ROBOT_STATUS), so that each image can be paired
// with the arm's configuration at its exposure time: the paper's X_BE_k comes from the joint
// encoders "at the current sample" (section IV), and at 30 Hz a camera frame rarely coincides
// with an encoder read. Positions are interpolated linearly in time between the two samples
// around the query; joint angles are not wrapped (every joint has limits inside (-pi, pi], see
// config/robot.yaml), so the straight line between two reads is the motion between them.
// With a sample on either side of those two, evenly spaced, the cubic through all four is
// used instead: an accelerating arm leaves the straight line (robot/joint_interpolation.h).

#include <cstdint>
#include <deque>
#include <optional>

#include <Eigen/Core>

#include "robot/serial_arm.h"

namespace pbvs {

struct JointHistoryOptions {
  double span_s = 2.0;  // s, samples older than the newest minus this are forgotten
  void Validate() const;
};

// How a query was answered.
enum class JointLookup {
  kInterpolated,   // between two samples (or exactly on one)
  kExtrapolated,   // after the newest sample, within the allowed extrapolation
  kNotYetCovered,  // after the newest sample, beyond it: wait for newer samples
  kTooOld,         // before the oldest sample kept
  kEmpty,          // no sample yet
};
const char* ToString(JointLookup lookup);

struct JointQuery {
  JointLookup lookup = JointLookup::kEmpty;
  JointVector position;  // rad; set for kInterpolated and kExtrapolated only
};

class JointHistory {
 public:
  JointHistory(int num_joints, const JointHistoryOptions& options);

  // Adds the sample read at `utime` (us). Returns false, keeping nothing, if it is not newer
  // than the newest sample (out of order or repeated). Throws std::invalid_argument if
  // `position` has the wrong size or is not finite.
  bool Add(int64_t utime, const JointVector& position);

  // The joint positions at `utime`: interpolated between the samples around it (the cubic
  // through them and their outer neighbours where those exist, else linearly); after the
  // newest sample, extrapolated linearly along the last two samples (held, with a single
  // sample) if at most max_extrapolation_us (>= 0) beyond it.
  JointQuery At(int64_t utime, int64_t max_extrapolation_us = 0) const;

  // The mean joint velocity (rad/s) over [from_utime, to_utime] (to > from), from a least-
  // squares quadratic in time through the samples of the window_us (> 0) that ends at the
  // newest sample or at to_utime, whichever is earlier (the samples nearest the horizon):
  // q(to) ~ q(from) + MeanVelocity * (to - from). A quadratic, because the rate that
  // carries q across the horizon is the one at its middle, and a straight line through the
  // window would give the rate at the window's middle, a horizon or more earlier, which
  // under the arm's acceleration misses by a * (that lag) * horizon. Returns nullopt with
  // fewer than 3 samples in the window, an empty horizon or a result that is not finite.
  std::optional<JointVector> MeanVelocity(int64_t from_utime, int64_t to_utime,
                                          int64_t window_us) const;

  bool empty() const { return samples_.empty(); }
  int size() const { return static_cast<int>(samples_.size()); }
  int64_t oldest_utime() const;  // throws std::logic_error when empty
  int64_t newest_utime() const;  // throws std::logic_error when empty
  int num_joints() const { return num_joints_; }
  void Clear() { samples_.clear(); }

 private:
  struct Sample {
    int64_t utime;
    JointVector position;
  };
  int num_joints_;
  int64_t span_us_;
  std::deque<Sample> samples_;  // strictly increasing utime
};

}  // namespace pbvs
