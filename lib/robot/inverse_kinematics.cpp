#include "robot/inverse_kinematics.h"

#include "geometry/so3.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Cholesky>

#include "robot/ik_residuals.h"

namespace pbvs {
namespace {

// The damping never drops below kMinDamping (keeps J^T J + lambda I positive definite at
// singular configurations); a step still failing at kMaxDamping is a gradient step so short
// that the cost is at a (possibly constrained) local minimum.
constexpr double kMinDamping = 1e-12;
constexpr double kMaxDamping = 1e12;
constexpr double kDampingFactor = 10.0;
// An accepted step that lowers the cost by less than this fraction means we have stalled.
constexpr double kMinRelativeCostDecrease = 1e-14;
// No joint moves more than this in one step (rad): a revolute joint's linearisation means
// little further out, and an uncapped Gauss-Newton step near a singularity can throw the arm
// onto a far branch or a limit. (Random trials: caps of 0.05-0.3 rad fail more often than
// 1 rad, because the short steps follow the gradient into local minima.)
constexpr double kMaxJointStep = 1.0;

void CheckPoseArgument(const Pose& X, const char* name) { CheckRigid(X, name); }

void CheckPointArgument(const Vector3& p, const char* name) {
  if (!p.allFinite()) {
    std::ostringstream msg;
    msg << name << ": expected finite numbers (m), received [" << p.transpose() << "]";
    throw std::invalid_argument(msg.str());
  }
}

double Cost(const IkResidual& residual) { return residual.value.squaredNorm(); }

// A joint sitting on a limit while the cost's descent direction -J^T r points out of range is
// held fixed for the step (its row and column of J^T J replaced by the identity's), so the
// free joints take a full Gauss-Newton step instead of a clamped one that need not descend
// (the projected Newton method, Bertsekas, SIAM J. Control Optim. 20(2), 1982).
void HoldJointsPushedOutOfRange(const SerialArm& arm, const JointVector& q, Eigen::MatrixXd* JtJ,
                                Eigen::VectorXd* Jtr) {
  for (int i = 0; i < arm.num_joints(); ++i) {
    const DhJoint& joint = arm.options().joints[i];
    const bool pushed_below = q[i] <= joint.min_position && (*Jtr)[i] > 0.0;
    const bool pushed_above = q[i] >= joint.max_position && (*Jtr)[i] < 0.0;
    if (!pushed_below && !pushed_above) continue;
    JtJ->row(i).setZero();
    JtJ->col(i).setZero();
    (*JtJ)(i, i) = 1.0;
    (*Jtr)[i] = 0.0;
  }
}

using ResidualFunction = std::function<IkResidual(const JointVector&)>;

// Levenberg-Marquardt on 0.5 |r(q)|^2, projected onto the joint limits if asked.
IkResult SolveLeastSquares(const SerialArm& arm, const ResidualFunction& residual_at,
                           const JointVector& q_seed, const IkOptions& options) {
  JointVector q = options.respect_limits ? arm.ClampToLimits(q_seed) : q_seed;
  IkResidual residual = residual_at(q);
  double damping = options.damping;
  const auto within_tolerance = [&options](const IkResidual& r) {
    return r.position_error <= options.position_tolerance &&
           r.rotation_error <= options.rotation_tolerance;
  };
  const int n = arm.num_joints();

  int iterations = 0;
  while (!within_tolerance(residual) && iterations < options.max_iterations) {
    ++iterations;
    Eigen::MatrixXd JtJ = residual.jacobian.transpose() * residual.jacobian;
    Eigen::VectorXd Jtr = residual.jacobian.transpose() * residual.value;
    if (options.respect_limits) HoldJointsPushedOutOfRange(arm, q, &JtJ, &Jtr);
    const double cost = Cost(residual);
    bool accepted = false;
    while (!accepted && damping <= kMaxDamping) {
      const Eigen::MatrixXd damped = JtJ + damping * Eigen::MatrixXd::Identity(n, n);
      JointVector step = -damped.ldlt().solve(Jtr);
      const double largest = step.cwiseAbs().maxCoeff();
      if (largest > kMaxJointStep) step *= kMaxJointStep / largest;
      JointVector q_trial = q + step;
      if (options.respect_limits) q_trial = arm.ClampToLimits(q_trial);
      try {
        IkResidual trial = residual_at(q_trial);
        if (Cost(trial) < cost) {
          q = q_trial;
          residual = std::move(trial);
          accepted = true;
        }
      } catch (const std::domain_error&) {
        // The trial step hit a point where the residual is undefined: shorten it.
      }
      damping = accepted ? std::max(damping / kDampingFactor, kMinDamping)
                         : damping * kDampingFactor;
    }
    if (!accepted || cost - Cost(residual) < kMinRelativeCostDecrease * cost) break;
  }

  IkResult result;
  result.q = q;
  result.position_error = residual.position_error;
  result.rotation_error = residual.rotation_error;
  result.iterations = iterations;
  result.converged = within_tolerance(residual);
  return result;
}

}  // namespace

void IkOptions::Validate() const {
  std::ostringstream msg;
  if (max_iterations < 1) {
    msg << "IkOptions.max_iterations: expected an integer >= 1, received " << max_iterations;
  } else if (!std::isfinite(position_tolerance) || position_tolerance < 0.0) {
    msg << "IkOptions.position_tolerance: expected a finite number >= 0 (m), received "
        << position_tolerance;
  } else if (!std::isfinite(rotation_tolerance) || rotation_tolerance < 0.0) {
    msg << "IkOptions.rotation_tolerance: expected a finite number >= 0 (rad), received "
        << rotation_tolerance;
  } else if (!std::isfinite(rotation_weight) || rotation_weight <= 0.0) {
    msg << "IkOptions.rotation_weight: expected a finite number > 0 (m/rad), received "
        << rotation_weight;
  } else if (!std::isfinite(damping) || damping <= 0.0) {
    msg << "IkOptions.damping: expected a finite number > 0, received " << damping;
  } else {
    return;
  }
  throw std::invalid_argument(msg.str());
}

IkResult SolveInverseKinematics(const SerialArm& arm, const Pose& X_BE_desired,
                                const JointVector& q_seed, const IkOptions& options) {
  options.Validate();
  CheckPoseArgument(X_BE_desired, "X_BE_desired");
  const auto residual_at = [&](const JointVector& q) {
    return FlangePoseResidual(arm, X_BE_desired, options.rotation_weight, q);
  };
  return SolveLeastSquares(arm, residual_at, q_seed, options);
}

IkResult SolveLookAtInverseKinematics(const SerialArm& arm, const Pose& X_EC,
                                      const Vector3& p_BC_desired, const Vector3& look_at_B,
                                      const JointVector& q_seed, const IkOptions& options) {
  options.Validate();
  CheckPoseArgument(X_EC, "X_EC");
  CheckPointArgument(p_BC_desired, "p_BC_desired");
  CheckPointArgument(look_at_B, "look_at_B");
  const double distance = (look_at_B - p_BC_desired).norm();
  if (distance < kMinLookAtDistance) {
    std::ostringstream msg;
    msg << "look_at_B: expected a point at least " << kMinLookAtDistance
        << " m from p_BC_desired, received one " << distance << " m from it";
    throw std::invalid_argument(msg.str());
  }
  const auto residual_at = [&](const JointVector& q) {
    return LookAtResidual(arm, X_EC, p_BC_desired, look_at_B, options.rotation_weight, q);
  };
  return SolveLeastSquares(arm, residual_at, q_seed, options);
}

}  // namespace pbvs
