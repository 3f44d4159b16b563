#include "estimator_node/end_effector_motion.h"

#include <cmath>

namespace pbvs {

std::optional<Pose> PredictEndEffectorMotion(const SerialArm& arm, const JointHistory& joints,
                                             const JointVector& q_now, int64_t now_utime, double dt,
                                             double velocity_window_s) {
  const Pose X_BE_now = arm.ForwardKinematics(q_now);  // throws on a wrong size
  if (!std::isfinite(dt) || dt <= 0.0 || !std::isfinite(velocity_window_s) ||
      velocity_window_s <= 0.0) {
    return std::nullopt;
  }
  const int64_t horizon_us = std::llround(dt * 1e6);
  const std::optional<JointVector> qdot =
      joints.MeanVelocity(now_utime, now_utime + horizon_us, std::llround(velocity_window_s * 1e6));
  if (!qdot || qdot->size() != q_now.size()) return std::nullopt;
  const JointVector q_pred = q_now + *qdot * dt;
  const Pose X_EpredEnow = arm.ForwardKinematics(q_pred).inverse() * X_BE_now;
  if (!X_EpredEnow.matrix().allFinite()) return std::nullopt;
  return X_EpredEnow;
}

}  // namespace pbvs
