#pragma once
// Whether the PBVS goal is one the arm can reach, checked before servoing rather than found
// out by a servo that stalls against a joint limit or a direction a 5-joint arm lacks.
//
// The goal X_EO* is relative, so it becomes an absolute flange pose only once the target is
// located: X_BE* = X_BO * X_EO*^-1 with X_BO = X_BE(q) * X_EO from the estimate. Before that,
// at start-up, only what X_EO* says on its own can be checked (CheckDesiredPoseSanity).
//
// The rotation a 5-joint arm lacks. At a given flange position a 5-joint arm has two
// rotations left (a CRS-like arm: the wrist pitch in its arm plane and the roll about the
// flange axis), so a target that is tilted across the arm plane (a real object, or an
// estimate tilted by a small hand-eye error) asks for a flange pose no joint angles give.
// Such a goal is not refused: it is defined in what the arm can do, the servo point P
// (the point the law holds exact, control/pbvs_law.h kTargetPoint) exactly where X_EO* puts
// it and the rotation as close to X_EO*'s as the joints that keep P there allow; the rest,
// a rotation about the one direction the arm lacks, is released and reported
// (ReachabilityResult::released_theta_u). It is a release only when what is left is
// orthogonal to every rotation the arm could still make with P held (the constrained
// optimum, not a joint limit in the way), and at most max_released_rotation.
// Derivation and the test over tilted targets: docs/closed_loop.md, "A goal the arm can
// reach".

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
  // rad, the largest rotation a goal may release (see above); 0 releases nothing, so any
  // rotation beyond rotation_tolerance is refused. It bounds how far the goal may be from the
  // X_EO* the config asked for, not an accuracy: a grasp that tolerates less says so here.
  double max_released_rotation = 0.5235987755982988;  // rad (30 deg), in [0, pi]
  // Throws std::invalid_argument naming the field that is wrong.
  void Validate() const;
};

struct ReachabilityResult {
  bool reachable = false;
  // Why not (for PBVS_STATUS and the log), or what was found when reachable.
  std::string message;
  Pose X_BE_desired = Pose::Identity();  // the goal flange pose (runtime check only)
  JointVector q_goal;                    // best IK answer (runtime check only)
  double position_error = 0.0;           // m, IK residual of the servo point P
  double rotation_error = 0.0;           // rad, |R_E*E| at q_goal (released included)
  // rad, theta*u of R_E*Eg, the reachable goal flange Eg in the desired E*: the rotation the
  // goal releases (zero when the arm reaches X_BE* whole; also set, though the goal is
  // reachable within rotation_tolerance anyway, for a residual below it).
  Vector3 released_theta_u = Vector3::Zero();
  Pose X_BE_goal = Pose::Identity();     // the reachable goal flange pose FK(q_goal)
  double released_rotation() const { return released_theta_u.norm(); }  // rad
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
// seed, the best answer refined with the servo point held (p_EP_desired: P in the desired
// flange frame E*, m; the flange origin by default); reachable if P is within
// position_tolerance, the joints within the margin of their limits, and the rotation left
// within rotation_tolerance or released (see above). Throws std::invalid_argument for
// invalid options, no seeds, bad seeds or a non-finite p_EP_desired.
ReachabilityResult CheckDesiredPoseReachable(const SerialArm& arm, const Pose& X_BO,
                                             const Pose& X_EO_desired,
                                             const std::vector<JointVector>& seeds,
                                             const ReachabilityOptions& options,
                                             const Vector3& p_EP_desired = Vector3::Zero());

}  // namespace pbvs
