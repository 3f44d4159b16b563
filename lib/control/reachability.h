#pragma once
// Whether the PBVS goal is one the arm can reach, checked before servoing rather than found
// out by a servo that stalls against a joint limit or a direction a 5-joint arm lacks.
//
// The goal X_EO* is relative, so it becomes an absolute flange pose only once the target is
// located: X_BE* = X_BO * X_EO*^-1 with X_BO = X_BE(q) * X_EO from the estimate. Before that,
// at start-up, only what X_EO* says on its own can be checked (CheckDesiredPoseSanity).

#include <string>
#include <vector>

#include "geometry/pose.h"
#include "robot/serial_arm.h"

namespace pbvs {

struct ReachabilityOptions {
  double min_target_depth = 0.05;     // m, target origin this far in front of the camera
  double position_tolerance = 0.002;  // m, IK residual still counted as reachable
  double rotation_tolerance = 0.017453292519943295;  // rad (1 deg), likewise
  double limit_margin = 0.05;         // rad, the goal's joints this far inside the limits
  // Throws std::invalid_argument naming the field that is wrong.
  void Validate() const;
};

struct ReachabilityResult {
  bool reachable = false;
  // Why not (for PBVS_STATUS and the log), or what was found when reachable.
  std::string message;
  Pose X_BE_desired = Pose::Identity();  // the goal flange pose (runtime check only)
  JointVector q_goal;                    // best IK answer (runtime check only)
  double position_error = 0.0;           // m, IK residual (runtime check only)
  double rotation_error = 0.0;           // rad
};

// The arm's coarse reach: the sum of its link lengths sqrt(a^2 + d^2), plus the offsets of
// X_B0 and X_NE (m). No two flange positions are farther apart than twice this.
double ArmReach(const SerialArm& arm);

// Start-up sanity of the goal alone: X_EO* finite and rigid, the target origin at least
// min_target_depth in front of the camera (z of p_CO* = X_EC^-1 p_EO*), and |p_EO*| within
// the arm's reach (a target farther from the flange than the whole arm is long is surely a
// config mistake). Throws std::invalid_argument for invalid options.
ReachabilityResult CheckDesiredPoseSanity(const SerialArm& arm, const Pose& X_EC,
                                          const Pose& X_EO_desired,
                                          const ReachabilityOptions& options);

// IK seeds for CheckDesiredPoseReachable around q: q itself, then q with each joint turned by
// every eighth of a turn (clamped into its limits). Inverse kinematics finds one branch per
// seed, and the branch a goal is reachable on (a 5-joint arm's wrist roll turned the other
// way round, its wrist flipped) may be far from where the arm is.
std::vector<JointVector> ReachabilitySeeds(const SerialArm& arm, const JointVector& q);

// Runtime check once the target is located at X_BO: inverse kinematics for X_BE* from each
// seed; reachable if the best answer is within the tolerances and the margin of the joint
// limits. Throws std::invalid_argument for invalid options, no seeds, or bad seeds.
ReachabilityResult CheckDesiredPoseReachable(const SerialArm& arm, const Pose& X_BO,
                                             const Pose& X_EO_desired,
                                             const std::vector<JointVector>& seeds,
                                             const ReachabilityOptions& options);

}  // namespace pbvs
