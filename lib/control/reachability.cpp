#include "control/reachability.h"

#include "geometry/so3.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "robot/inverse_kinematics.h"

namespace pbvs {
namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;

}  // namespace

void ReachabilityOptions::Validate() const {
  std::ostringstream msg;
  if (!(std::isfinite(min_target_depth) && min_target_depth > 0.0)) {
    msg << "reachability min_target_depth: expected a finite number > 0 m, received "
        << min_target_depth;
  } else if (!(std::isfinite(position_tolerance) && position_tolerance > 0.0)) {
    msg << "reachability position_tolerance: expected a finite number > 0 m, received "
        << position_tolerance;
  } else if (!(std::isfinite(rotation_tolerance) && rotation_tolerance > 0.0)) {
    msg << "reachability rotation_tolerance: expected a finite number > 0 rad, received "
        << rotation_tolerance;
  } else if (!(std::isfinite(limit_margin) && limit_margin >= 0.0)) {
    msg << "reachability limit_margin: expected a finite number >= 0 rad, received "
        << limit_margin;
  } else {
    return;
  }
  throw std::invalid_argument(msg.str());
}

double ArmReach(const SerialArm& arm) {
  double reach = arm.options().X_B0.translation().norm() +
                 arm.options().X_NE.translation().norm();
  for (const DhJoint& joint : arm.options().joints) reach += std::hypot(joint.a, joint.d);
  return reach;
}

std::vector<JointVector> ReachabilitySeeds(const SerialArm& arm, const JointVector& q) {
  std::vector<JointVector> seeds = {q};
  for (int i = 0; i < arm.num_joints(); ++i) {
    for (int k = 1; k < 8; ++k) {
      JointVector seed = q;
      seed[i] += 2.0 * M_PI * k / 8.0;
      seeds.push_back(arm.ClampToLimits(seed));
    }
  }
  return seeds;
}

ReachabilityResult CheckDesiredPoseSanity(const SerialArm& arm, const Pose& X_EC,
                                          const Pose& X_EO_desired,
                                          const ReachabilityOptions& options) {
  options.Validate();
  ReachabilityResult result;
  std::ostringstream msg;
  if (!IsRigid(X_EO_desired)) {
    msg << "desired X_EO: expected a finite rigid pose, received NaN, infinity or a "
           "rotation that is not orthonormal";
    result.message = msg.str();
    return result;
  }
  const Vector3 p_EO = X_EO_desired.translation();
  const Vector3 p_CO = X_EC.inverse(Eigen::Isometry) * p_EO;
  const double reach = ArmReach(arm);
  if (!(p_CO.z() >= options.min_target_depth)) {
    msg << "desired X_EO puts the target origin at depth " << p_CO.z()
        << " m along the camera axis (p_CO = [" << p_CO.transpose()
        << "] m): expected at least " << options.min_target_depth
        << " m in front of the camera";
  } else if (p_EO.norm() > reach) {
    msg << "desired X_EO puts the target " << p_EO.norm()
        << " m from the flange: expected at most the arm's reach of " << reach << " m";
  } else {
    result.reachable = true;
    msg << "desired X_EO: target " << p_EO.norm() << " m from the flange, " << p_CO.z()
        << " m in front of the camera";
  }
  result.message = msg.str();
  return result;
}

ReachabilityResult CheckDesiredPoseReachable(const SerialArm& arm, const Pose& X_BO,
                                             const Pose& X_EO_desired,
                                             const std::vector<JointVector>& seeds,
                                             const ReachabilityOptions& options) {
  options.Validate();
  if (seeds.empty()) throw std::invalid_argument("reachability: expected >= 1 IK seed");
  ReachabilityResult result;
  std::ostringstream msg;
  if (!IsRigid(X_BO) || !IsRigid(X_EO_desired)) {
    msg << "cannot check the desired pose: expected finite rigid X_BO and X_EO*, received "
           "NaN, infinity or a rotation that is not orthonormal";
    result.message = msg.str();
    return result;
  }
  result.X_BE_desired = X_BO * X_EO_desired.inverse(Eigen::Isometry);
  IkOptions ik_options;
  ik_options.max_iterations = 200;
  // Tolerances far below the acceptance ones, so a reachable goal is solved to the end.
  ik_options.position_tolerance = 1e-3 * options.position_tolerance;
  ik_options.rotation_tolerance = 1e-3 * options.rotation_tolerance;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const JointVector& seed : seeds) {
    const IkResult ik = SolveInverseKinematics(arm, result.X_BE_desired, seed, ik_options);
    // Scale each residual by its tolerance so neither unit dominates the choice.
    const double cost = std::pow(ik.position_error / options.position_tolerance, 2) +
                        std::pow(ik.rotation_error / options.rotation_tolerance, 2);
    const bool within = arm.WithinLimits(ik.q, options.limit_margin);
    // Prefer answers inside the margins, then the smaller residual.
    const double ranked = within ? cost : cost + 1e6;
    if (ranked < best_cost) {
      best_cost = ranked;
      result.q_goal = ik.q;
      result.position_error = ik.position_error;
      result.rotation_error = ik.rotation_error;
    }
  }
  const Vector3 p_BE = result.X_BE_desired.translation();
  const Vector3 z_E = result.X_BE_desired.linear().col(2);
  msg << "the goal flange pose X_BE* = X_BO * X_EO*^-1 (p_BE* = [" << p_BE.transpose()
      << "] m, flange axis z_E in B = [" << z_E.transpose() << "])";
  if (result.position_error > options.position_tolerance ||
      result.rotation_error > options.rotation_tolerance) {
    msg << " is out of the arm's reach: the closest the arm gets is "
        << 1e3 * result.position_error << " mm and "
        << kDegreesPerRadian * result.rotation_error << " deg away, expected at most "
        << 1e3 * options.position_tolerance << " mm and "
        << kDegreesPerRadian * options.rotation_tolerance << " deg";
  } else if (!arm.WithinLimits(result.q_goal, options.limit_margin)) {
    msg << " needs joints [" << result.q_goal.transpose()
        << "] rad, expected every joint at least " << options.limit_margin
        << " rad inside its limits";
    for (int i = 0; i < arm.num_joints(); ++i) {
      const DhJoint& joint = arm.options().joints[i];
      if (result.q_goal[i] < joint.min_position + options.limit_margin ||
          result.q_goal[i] > joint.max_position - options.limit_margin) {
        msg << " (joint '" << joint.name << "' at " << result.q_goal[i] << " rad, limits ["
            << joint.min_position << ", " << joint.max_position << "])";
      }
    }
  } else {
    result.reachable = true;
    msg << " is reachable at q = [" << result.q_goal.transpose() << "] rad";
  }
  result.message = msg.str();
  return result;
}

}  // namespace pbvs
