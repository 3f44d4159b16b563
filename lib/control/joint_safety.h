#pragma once
// Joint-space safety for commands sent to the arm: velocity limits by uniform scaling (so the
// direction of the step, and thus the servo's straight-line intent, is kept) and position
// limits with margins by clamping.

#include "robot/serial_arm.h"

namespace pbvs {

// Scales *q_dot as a whole by s in (0, 1] so that no joint exceeds
// velocity_factor * max_velocity_i, and returns s (1 when already within the limits).
// Throws std::invalid_argument if q_dot has the wrong size or is not finite, or
// velocity_factor is not in (0, 1].
double ScaleToVelocityLimits(const SerialArm& arm, double velocity_factor, JointVector* q_dot);

// The position command q_from + q_dot * dt, clamped into [min + margin, max - margin] per joint
// (SerialArm::ClampToLimits). Throws std::invalid_argument for sizes, non-finite values, or
// dt < 0.
JointVector StepWithinLimits(const SerialArm& arm, const JointVector& q_from,
                             const JointVector& q_dot, double dt, double position_margin);

// Where the next position step starts: the last command, but no farther than `tolerance`
// from the measurement per joint, i.e. q_measured + clamp(q_last_command - q_measured, +-tol).
// Stepping from the measurement alone stalls short of the goal with quantised encoders: a
// step smaller than half an encoder count rounds back to the same reading, and the same
// command, for ever. Stepping from the command alone runs away from an arm that lags. Throws
// std::invalid_argument for sizes, non-finite values, or tolerance < 0.
JointVector StepBase(const SerialArm& arm, const JointVector& q_measured,
                     const JointVector& q_last_command, double tolerance);

// True if v has n entries, all finite.
bool IsFiniteOfSize(const Eigen::VectorXd& v, int n);

}  // namespace pbvs
