#pragma once
// The end-effector's own motion over the prediction horizon, from the encoders, for the
// ego-motion-aided FEATURE_PREDICTION (pose_ekf.ego_motion; pose_process_model.h has the
// transition it feeds). With the target stationary, the relative pose one horizon ahead is
//   X_{E_pred}O = X_{E_pred E_now} X_{E_now}O,   X_{E_pred E_now} = FK(q_pred)^-1 FK(q_now),
// with q_pred = q_now + qdot dt and qdot the mean joint velocity over the horizon estimated
// from the recent ROBOT_STATUS samples (JointHistory::MeanVelocity).

#include <cstdint>
#include <optional>

#include "estimator_node/joint_history.h"
#include "geometry/pose.h"
#include "robot/serial_arm.h"

namespace pbvs {

// X_{E_pred E_now} for the horizon [now_utime, now_utime + dt] (dt > 0 s), with q_now the
// joints at now_utime and the velocity fitted over the last velocity_window_s (> 0) of
// `joints`. Returns nullopt (the caller keeps the constant-velocity prediction) with too few
// samples in the window, a horizon that is not > 0 or a result that is not finite. Throws
// std::invalid_argument if q_now has the wrong size for `arm`.
std::optional<Pose> PredictEndEffectorMotion(const SerialArm& arm, const JointHistory& joints,
                                             const JointVector& q_now, int64_t now_utime, double dt,
                                             double velocity_window_s);

}  // namespace pbvs
