#pragma once
// Inverse kinematics of a SerialArm by Levenberg-Marquardt (damped least squares) on the
// residuals of robot/ik_residuals.h. Joint limits are kept by clamping every step.

#include "geometry/pose.h"
#include "robot/serial_arm.h"

namespace pbvs {

struct IkOptions {
  int max_iterations = 100;           // linearisations of the residual, >= 1
  double position_tolerance = 1e-10;  // m, >= 0
  double rotation_tolerance = 1e-10;  // rad, >= 0
  double rotation_weight = 0.1;       // m per rad, > 0: trades rotation error against position
  double damping = 1e-6;              // Levenberg-Marquardt damping start, m^2/rad^2, > 0
  bool respect_limits = true;         // clamp the seed and every step into the joint limits
  // Throws std::invalid_argument naming the field that is wrong.
  void Validate() const;
};

struct IkResult {
  JointVector q;
  double position_error = 0.0;  // m, |p_BE(q) - p_BE*| (look-at: |p_BC(q) - p_BC*|)
  double rotation_error = 0.0;  // rad, angle of R_BE(q)^T R_BE* (look-at: z_C to the point)
  int iterations = 0;           // linearisations used
  bool converged = false;       // both errors within tolerance
};

// Damped least squares inverse kinematics for a flange pose X_BE*, starting at q_seed.
// A 5-DOF arm cannot reach every 6-DOF pose: the result is then the weighted least-squares
// compromise with converged = false. Throws std::invalid_argument for a q_seed of the wrong
// size or not finite, or invalid options.
IkResult SolveInverseKinematics(const SerialArm& arm, const Pose& X_BE_desired,
                                const JointVector& q_seed, const IkOptions& options = {});

// Inverse kinematics for the camera: put the camera centre at p_BC_desired with its optical
// axis (z_C) pointing at look_at_B. Five constraints for a 5-DOF arm; the rotation about the
// optical axis is left to the arm. converged = false if not reachable. Throws
// std::invalid_argument for bad q_seed or options, or look_at_B at p_BC_desired.
IkResult SolveLookAtInverseKinematics(const SerialArm& arm, const Pose& X_EC,
                                      const Vector3& p_BC_desired, const Vector3& look_at_B,
                                      const JointVector& q_seed, const IkOptions& options = {});

}  // namespace pbvs
