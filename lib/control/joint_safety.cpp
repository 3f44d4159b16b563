#include "control/joint_safety.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pbvs {
namespace {

void CheckJoints(const SerialArm& arm, const JointVector& v, const char* name) {
  if (!IsFiniteOfSize(v, arm.num_joints())) {
    std::ostringstream msg;
    msg << name << ": expected " << arm.num_joints() << " finite values, received "
        << v.size() << (v.allFinite() ? "" : " with NaN or infinity");
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

bool IsFiniteOfSize(const Eigen::VectorXd& v, int n) { return v.size() == n && v.allFinite(); }

double ScaleToVelocityLimits(const SerialArm& arm, double velocity_factor, JointVector* q_dot) {
  CheckJoints(arm, *q_dot, "joint velocity q_dot");
  if (!(velocity_factor > 0.0 && velocity_factor <= 1.0)) {
    std::ostringstream msg;
    msg << "velocity limit factor: expected a number in (0, 1], received " << velocity_factor;
    throw std::invalid_argument(msg.str());
  }
  // The largest ratio |q_dot_i| / limit_i decides: scaling every joint by the same factor
  // keeps the flange moving along the direction the servo asked for, only slower.
  double worst_ratio = 0.0;
  for (int i = 0; i < arm.num_joints(); ++i) {
    const double limit = velocity_factor * arm.options().joints[i].max_velocity;
    worst_ratio = std::max(worst_ratio, std::abs((*q_dot)[i]) / limit);
  }
  if (worst_ratio <= 1.0) return 1.0;
  const double scale = 1.0 / worst_ratio;
  *q_dot *= scale;
  return scale;
}

JointVector StepBase(const SerialArm& arm, const JointVector& q_measured,
                     const JointVector& q_last_command, double tolerance) {
  CheckJoints(arm, q_measured, "measured joint position");
  CheckJoints(arm, q_last_command, "last commanded joint position");
  if (!(std::isfinite(tolerance) && tolerance >= 0.0)) {
    std::ostringstream msg;
    msg << "step base tolerance: expected a finite number >= 0 rad, received " << tolerance;
    throw std::invalid_argument(msg.str());
  }
  return q_measured +
         (q_last_command - q_measured).cwiseMax(-tolerance).cwiseMin(tolerance);
}

JointVector StepWithinLimits(const SerialArm& arm, const JointVector& q_from,
                             const JointVector& q_dot, double dt, double position_margin) {
  CheckJoints(arm, q_from, "joint position");
  CheckJoints(arm, q_dot, "joint velocity q_dot");
  if (!(std::isfinite(dt) && dt >= 0.0)) {
    std::ostringstream msg;
    msg << "command step dt: expected a finite time >= 0 s, received " << dt;
    throw std::invalid_argument(msg.str());
  }
  return arm.ClampToLimits(q_from + q_dot * dt, position_margin);
}

}  // namespace pbvs
