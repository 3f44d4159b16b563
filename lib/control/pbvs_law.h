#pragma once
// The position-based visual servoing law, computed by ViSP's vpServo (only pbvs_law.cpp
// includes ViSP).
//
// Frames (docs/DESIGN.md): B base, E the current flange, E* the flange where it should end up, O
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
// desired pose is one the arm can reach (see control/reachability.h). That step weighs a
// radian like a metre, so an unreachable tilt of the estimated target (a 5-joint arm cannot
// tilt its flange across its arm plane) pulls the flange millimetres off the goal position.
// PbvsPriority::kTranslationFirst solves the two tasks in order instead (Siciliano & Slotine,
// "A general framework for managing multiple tasks in highly redundant robotic systems",
// ICAR 1991): with J = L * eJe split into rows J_t (translation) and J_r (rotation),
//   q1    = J_t^+ e_t,   P_t = I - J_t^+ J_t
//   qdot  = -lambda * (q1 + (J_r P_t)^+ (e_r - J_r q1))
// so the translation converges exactly and the rotation as far as the joints left over
// allow. On an arm that can reach the goal pose both parts vanish together, as with vpServo's
// step; vpServo still supplies L, e and lambda.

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

enum class PbvsPriority {
  kNone,              // vpServo's -lambda (L eJe)^+ e
  kTranslationFirst,  // the two-level step above
};

// What the translation part of e is (the rotation part is always theta*u of R_S*S):
enum class PbvsTranslationFeature {
  // p_S*S, the servo frame's origin in the desired one (vpFeatureTranslation::cdMc): that
  // origin moves on a straight line.
  kServoFrame,
  // p_SP - p_S*P for a point P of the target (vpFeatureTranslation::cMo, P for o): P moves on
  // a straight line in S. With S the camera and P the target's centroid, the centroid's
  // image moves on a straight line between its images at the start and at the goal, so a
  // target seen whole at both ends stays in view on the way (the camera itself does not
  // move straight).
  kTargetPoint,
};

struct PbvsLawOptions {
  PbvsGain gain;
  PbvsPriority priority = PbvsPriority::kNone;
  Pose X_ES = Pose::Identity();  // the servo frame S in the flange frame
  PbvsTranslationFeature translation = PbvsTranslationFeature::kServoFrame;
  // kTargetPoint: while |theta u| exceeds this (rad; 0 = never), the desired P is taken at
  // its current distance from S (s_t* scaled by |s_t| / |s_t*|): the frame turns about P
  // before it closes in, so a target that fits the image where the servo starts is not
  // turned while it fills the image near the goal. Beyond that the law is unchanged.
  double align_before_approach = 0.0;
};

// One evaluation of the law, servoing the frame S rigidly attached to the flange (X_ES): S = E
// as above, or S = C, the wrist camera. The features are then those of X_S*S =
// X_ES^-1 X_E*E X_ES and cVe the twist transform from E to S (vpVelocityTwistMatrix(sMe)), so
// S's origin moves on a straight line and the frame turns about it: servoing the camera keeps
// the target, which its optical axis points at, in view while the flange turns (the camera
// sits off the flange's axis and would swing round it).
struct PbvsStep {
  JointVector q_dot;                 // rad/s, size n
  Vector6 error = Vector6::Zero();   // e = [p_S*S; theta*u(R_S*S)] (m, rad)
  // The part of e the whole step q_dot / lambda takes out, -L eJe q_dot / lambda (for kNone
  // e's projection onto the range of L eJe; for kTranslationFirst all of the translation and
  // the rotation as far as the joints it leaves free allow); e minus this is what the arm
  // cannot reach. Equal to e on an arm that reaches the goal.
  Vector6 reducible_error = Vector6::Zero();
  Matrix6 interaction = Matrix6::Zero();                    // L
  Eigen::Matrix<double, 6, Eigen::Dynamic> task_jacobian;   // L * cVe * eJe, 6 x n
  double gain = 0.0;                 // 1/s, lambda actually applied
};

// Holds one vpServo task (features, gain, servo type) across calls.
class PbvsLaw {
 public:
  // Throws std::invalid_argument for an invalid gain or a non-rigid X_ES.
  explicit PbvsLaw(const PbvsLawOptions& options);
  explicit PbvsLaw(const PbvsGain& gain) : PbvsLaw(PbvsLawOptions{gain}) {}
  ~PbvsLaw();
  PbvsLaw(const PbvsLaw&) = delete;
  PbvsLaw& operator=(const PbvsLaw&) = delete;

  // The joint velocity that drives X_EO towards X_EO_desired, given eJe (FlangeJacobian at
  // the measured joints); p_OP is the target point of kTargetPoint (m, in O). Throws
  // std::invalid_argument for non-finite or non-rigid poses, a non-finite p_OP or a Jacobian
  // that is not 6 x n (n >= 1) with finite entries.
  PbvsStep Compute(const Pose& X_EO, const Pose& X_EO_desired,
                   const Eigen::Matrix<double, 6, Eigen::Dynamic>& eJe,
                   const Vector3& p_OP = Vector3::Zero());

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  PbvsLawOptions options_;
};

}  // namespace pbvs
