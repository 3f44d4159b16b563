#include "control/reachability.h"

#include "geometry/so3.h"

#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "robot/inverse_kinematics.h"

namespace pbvs {
namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;
// rad: a rotation left this small is the solver's round-off, not a release.
constexpr double kNegligibleRotation = 1e-7;

// The arm with its flange moved to the point Q fixed in E at p_EQ: its flange pose task is
// "Q at p_BQ*, R_BE at R_BE*", and a solver that holds its position holds Q.
SerialArm WithFlangePoint(const SerialArm& arm, const Vector3& p_EQ) {
  SerialArmOptions options = arm.options();
  options.X_NE = options.X_NE * MakePose(Matrix3::Identity(), p_EQ);
  return SerialArm(options);
}

// The rotation the joints could still take out of r (rotation vector in B) with the flange
// point held: r's projection onto the range of J_r (I - J_t^+ J_t), J = [J_t; J_r] the
// geometric Jacobian in B of the arm whose flange point is held. Zero at the constrained
// optimum; not zero where a joint limit, not the arm's design, leaves the rotation.
Vector3 RotationTheJointsCouldTakeOut(const SerialArm& arm, const JointVector& q,
                                      const Vector3& r) {
  const ArmJacobian J = arm.Jacobian(q);
  const Eigen::MatrixXd J_t = J.topRows<3>();
  const Eigen::MatrixXd J_r = J.bottomRows<3>();
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> J_t_inverse(J_t);
  const Eigen::MatrixXd P_t =
      Eigen::MatrixXd::Identity(q.size(), q.size()) - J_t_inverse.pseudoInverse() * J_t;
  const Eigen::MatrixXd A = J_r * P_t;
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> A_inverse(A);
  return A * (A_inverse.pseudoInverse() * r);
}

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
  } else if (!(max_released_rotation >= 0.0 && max_released_rotation <= M_PI)) {
    msg << "reachability max_released_rotation: expected a number in [0, pi] rad, received "
        << max_released_rotation;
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
                                             const ReachabilityOptions& options,
                                             const Vector3& p_EP_desired) {
  options.Validate();
  if (seeds.empty()) throw std::invalid_argument("reachability: expected >= 1 IK seed");
  if (!p_EP_desired.allFinite()) {
    throw std::invalid_argument("reachability p_EP_desired: expected finite numbers (m)");
  }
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
  // The best answer refined with the servo point P held (position first): the rotation then
  // as close as the joints that keep P allow. A weighted least squares with a rotation weight
  // so small (1e-3 m/rad) that P's residual is below 1e-9 m whatever rotation is left.
  const SerialArm held = WithFlangePoint(arm, p_EP_desired);
  const Pose X_BQ_desired = result.X_BE_desired * MakePose(Matrix3::Identity(), p_EP_desired);
  IkOptions held_options = ik_options;
  held_options.rotation_weight = 1e-3;
  held_options.damping = 1e-12;
  const IkResult refined = SolveInverseKinematics(held, X_BQ_desired, result.q_goal, held_options);
  if (refined.position_error <= options.position_tolerance &&
      (arm.WithinLimits(refined.q, options.limit_margin) ||
       !arm.WithinLimits(result.q_goal, options.limit_margin))) {
    result.q_goal = refined.q;
  }
  result.X_BE_goal = arm.ForwardKinematics(result.q_goal);
  result.position_error = ((result.X_BE_goal * p_EP_desired) - X_BQ_desired.translation()).norm();
  const Matrix3 R_EdEg = result.X_BE_desired.linear().transpose() * result.X_BE_goal.linear();
  const Eigen::AngleAxisd released(R_EdEg);
  result.rotation_error = released.angle();
  // The rotation left, as the rotation vector log(R_BEg R_BE*^T) in B.
  const Vector3 r_B = result.X_BE_desired.linear() * (released.angle() * released.axis());
  const double could_take_out =
      RotationTheJointsCouldTakeOut(held, result.q_goal, r_B).norm();

  const Vector3 p_BE = result.X_BE_desired.translation();
  const Vector3 z_E = result.X_BE_desired.linear().col(2);
  msg << "the goal flange pose X_BE* = X_BO * X_EO*^-1 (p_BE* = [" << p_BE.transpose()
      << "] m, flange axis z_E in B = [" << z_E.transpose() << "])";
  const bool rotation_whole = result.rotation_error <= options.rotation_tolerance;
  const bool releasable = result.rotation_error <= options.max_released_rotation &&
                          could_take_out <= options.rotation_tolerance;
  if (result.position_error > options.position_tolerance || !(rotation_whole || releasable)) {
    msg << " is out of the arm's reach: the closest the arm gets is "
        << 1e3 * result.position_error << " mm and "
        << kDegreesPerRadian * result.rotation_error << " deg away, expected at most "
        << 1e3 * options.position_tolerance << " mm and "
        << kDegreesPerRadian * options.rotation_tolerance << " deg";
    if (result.position_error <= options.position_tolerance) {
      if (result.rotation_error > options.max_released_rotation) {
        msg << " (or a release of at most " << kDegreesPerRadian * options.max_released_rotation
            << " deg of the rotation the arm lacks: max_released_rotation)";
      } else {
        msg << " (" << kDegreesPerRadian * could_take_out
            << " deg of it is a rotation the joints could make but do not reach: a joint "
               "limit in the way)";
      }
    }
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
    // What is left is released, however small: the goal is the pose the arm reaches (within
    // rotation_tolerance the servo would reach it anyway; beyond it only as a release).
    if (result.rotation_error > kNegligibleRotation) {
      result.released_theta_u = released.angle() * released.axis();
    }
    if (!rotation_whole) {
      msg << " with " << kDegreesPerRadian * result.rotation_error
          << " deg released about [" << released.axis().transpose()
          << "] in E* (the rotation the arm lacks there; the servo point is exact)";
    } else if (result.rotation_error > kNegligibleRotation) {
      msg << " (" << kDegreesPerRadian * result.rotation_error
          << " deg of the rotation released, within the tolerance)";
    }
  }
  result.message = msg.str();
  return result;
}

}  // namespace pbvs
