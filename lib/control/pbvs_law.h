#pragma once
// The position-based visual servoing law, computed by ViSP's vpServo (only pbvs_law.cpp
// includes ViSP).
//
// Frames (DESIGN.md): B base, E the current flange, E* the flange where it should end up, O
// the target. The estimator gives X_EO; the config gives the desired X_E*O (written
// X_EO_desired). Since the estimate is of O in E, the "camera" of vpServo is the flange E:
//   X_E*E = X_E*O * X_EO^-1                      (ViSP's cdMc with c = E, cd = E*)
//   s     = [p_E*E; theta*u(R_E*E)], both expressed in E*, and s* = 0 (E = E*)
//   e     = s - s*                               (vpFeatureTranslation::cdMc,
//                                                 vpFeatureThetaU::cdRc)
//   de/dt = L * V_E,   L = [R_E*E, 0; 0, L_thetau]   with V_E = [v_E; w_E] the flange's
//                                                 twist (E origin velocity, angular
//                                                 velocity) expressed in E
//   V_E   = cVe * eJe * qdot with cVe = I (the servo frame is E itself) and eJe the arm's
//           geometric Jacobian rotated into E (FlangeJacobian below)
//   qdot  = -lambda * (L * eJe)^+ * e            (vpServo::EYEINHAND_L_cVe_eJe, L at the
//                                                 current s, Moore-Penrose pseudo-inverse)
// For a 5-joint arm L * eJe is 6 x 5: qdot is the least-squares step, exact whenever the
// desired pose is one the arm can reach (see control/reachability.h).

#include <memory>

#include <Eigen/Core>

#include "geometry/pose.h"
#include "robot/serial_arm.h"

namespace pbvs {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

// The PBVS error of X_E*E (the message servo_status_t carries the same numbers).
struct PbvsError {
  Vector3 translation = Vector3::Zero();  // m, p_E*E expressed in E*
  Vector3 theta_u = Vector3::Zero();      // rad, axis-angle of R_E*E
  Vector6 vector() const;                 // [translation; theta_u], ViSP's e
  double translation_norm() const { return translation.norm(); }  // m
  double rotation_norm() const { return theta_u.norm(); }         // rad, in [0, pi]
};

// X_E*E = X_EO_desired * X_EO^-1 split into p_E*E and theta*u (Eigen only; the law below
// computes the same e inside vpServo).
Pose DesiredToCurrentFlange(const Pose& X_EO, const Pose& X_EO_desired);
PbvsError ComputePbvsError(const Pose& X_EO, const Pose& X_EO_desired);

// eJe: the geometric Jacobian of SerialArm (rows [v_B; w_B]) with both halves rotated into
// the flange frame, eJe = diag(R_EB, R_EB) * J_B, so eJe * qdot = V_E as above.
ArmJacobian FlangeJacobian(const SerialArm& arm, const JointVector& q);

// lambda(x) = (at_zero - at_infinity) * exp(-slope_at_zero * x / (at_zero - at_infinity))
//             + at_infinity   (ViSP's vpAdaptiveGain; x = |(L eJe)^+ e|_inf, as vpServo uses),
// a constant gain when at_zero == at_infinity. A gain that grows near zero error speeds up
// the end of the approach without a fast start far away.
struct PbvsGain {
  double at_zero = 1.0;        // 1/s, > 0
  double at_infinity = 0.4;    // 1/s, > 0 and <= at_zero
  double slope_at_zero = 10.0; // 1/s per unit of x, > 0 (unused for a constant gain)
  static PbvsGain Constant(double gain);
  bool is_constant() const { return at_zero == at_infinity; }
  double Evaluate(double x) const;
  // Throws std::invalid_argument naming the field that is wrong.
  void Validate() const;
};

// One evaluation of the law.
struct PbvsStep {
  JointVector q_dot;                 // rad/s, -lambda (L eJe)^+ e, size n
  Vector6 error = Vector6::Zero();   // e = [p_E*E; theta*u(R_E*E)] (m, rad)
  Matrix6 interaction = Matrix6::Zero();                    // L
  Eigen::Matrix<double, 6, Eigen::Dynamic> task_jacobian;   // L * cVe * eJe, 6 x n
  double gain = 0.0;                 // 1/s, lambda actually applied
};

// Holds one vpServo task (features, gain, servo type) across calls.
class PbvsLaw {
 public:
  // Throws std::invalid_argument for an invalid gain.
  explicit PbvsLaw(const PbvsGain& gain);
  ~PbvsLaw();
  PbvsLaw(const PbvsLaw&) = delete;
  PbvsLaw& operator=(const PbvsLaw&) = delete;

  // The joint velocity that drives X_EO towards X_EO_desired, given eJe (FlangeJacobian at
  // the measured joints). Throws std::invalid_argument for non-finite or non-rigid poses or
  // a Jacobian that is not 6 x n (n >= 1) with finite entries.
  PbvsStep Compute(const Pose& X_EO, const Pose& X_EO_desired,
                   const Eigen::Matrix<double, 6, Eigen::Dynamic>& eJe);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pbvs
