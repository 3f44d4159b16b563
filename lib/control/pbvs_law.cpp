#include "control/pbvs_law.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpVelocityTwistMatrix.h>
#include <visp3/visual_features/vpFeatureThetaU.h>
#include <visp3/visual_features/vpFeatureTranslation.h>
#include <visp3/vs/vpAdaptiveGain.h>
#include <visp3/vs/vpServo.h>

#include "geometry/visp_adapter.h"

namespace pbvs {
namespace {

void CheckPoseArgument(const Pose& X, const char* name) {
  if (!X.matrix().allFinite()) {
    throw std::invalid_argument(std::string("PBVS law: ") + name +
                                ": expected finite numbers, received NaN or infinity");
  }
  CheckRotation(X.linear(), (std::string("PBVS law: ") + name + " rotation").c_str());
}

}  // namespace

Vector6 PbvsError::vector() const {
  Vector6 e;
  e << translation, theta_u;
  return e;
}

Pose DesiredToCurrentFlange(const Pose& X_EO, const Pose& X_EO_desired) {
  // X_E*E = X_E*O * X_OE.
  return X_EO_desired * X_EO.inverse(Eigen::Isometry);
}

PbvsError ComputePbvsError(const Pose& X_EO, const Pose& X_EO_desired) {
  const Pose X_EdE = DesiredToCurrentFlange(X_EO, X_EO_desired);
  const Eigen::AngleAxisd angle_axis(Matrix3(X_EdE.linear()));
  PbvsError error;
  error.translation = X_EdE.translation();
  error.theta_u = angle_axis.angle() * angle_axis.axis();
  return error;
}

ArmJacobian FlangeJacobian(const SerialArm& arm, const JointVector& q) {
  const Matrix3 R_EB = arm.ForwardKinematics(q).linear().transpose();
  ArmJacobian J = arm.Jacobian(q);
  J.topRows<3>() = R_EB * J.topRows<3>();
  J.bottomRows<3>() = R_EB * J.bottomRows<3>();
  return J;
}

PbvsGain PbvsGain::Constant(double gain) {
  PbvsGain constant;
  constant.at_zero = constant.at_infinity = gain;
  return constant;
}

double PbvsGain::Evaluate(double x) const {
  if (is_constant()) return at_zero;
  const double span = at_zero - at_infinity;
  return span * std::exp(-slope_at_zero * x / span) + at_infinity;
}

void PbvsGain::Validate() const {
  std::ostringstream msg;
  if (!(std::isfinite(at_infinity) && at_infinity > 0.0)) {
    msg << "gain at_infinity: expected a finite number > 0 (1/s), received " << at_infinity;
  } else if (!(std::isfinite(at_zero) && at_zero >= at_infinity)) {
    msg << "gain at_zero: expected a finite number >= at_infinity (" << at_infinity
        << " 1/s), received " << at_zero;
  } else if (!is_constant() && !(std::isfinite(slope_at_zero) && slope_at_zero > 0.0)) {
    msg << "gain slope_at_zero: expected a finite number > 0, received " << slope_at_zero;
  } else {
    return;
  }
  throw std::invalid_argument(msg.str());
}

struct PbvsLaw::Impl {
  // s: built from X_E*E at every call. s*: E = E*, so zero translation and rotation.
  vpFeatureTranslation s_translation{vpFeatureTranslation::cdMc};
  vpFeatureThetaU s_theta_u{vpFeatureThetaU::cdRc};
  vpFeatureTranslation s_translation_desired{vpFeatureTranslation::cdMc};
  vpFeatureThetaU s_theta_u_desired{vpFeatureThetaU::cdRc};
  // Declared last so it is destroyed first: vpServo keeps pointers to the features above.
  vpServo task;
};

PbvsLaw::PbvsLaw(const PbvsGain& gain) : impl_(std::make_unique<Impl>()) {
  gain.Validate();
  vpServo& task = impl_->task;
  task.setServo(vpServo::EYEINHAND_L_cVe_eJe);
  // L at the current features: the exact derivative of e, so the step is Gauss-Newton.
  task.setInteractionMatrixType(vpServo::CURRENT, vpServo::PSEUDO_INVERSE);
  // The servo frame is the flange E itself (the estimate is X_EO), so cVe is the identity.
  task.set_cVe(vpVelocityTwistMatrix());
  if (gain.is_constant()) {
    task.setLambda(gain.at_zero);
  } else {
    task.setLambda(gain.at_zero, gain.at_infinity, gain.slope_at_zero);
  }
  task.addFeature(impl_->s_translation, impl_->s_translation_desired);
  task.addFeature(impl_->s_theta_u, impl_->s_theta_u_desired);
}

PbvsLaw::~PbvsLaw() = default;

PbvsStep PbvsLaw::Compute(const Pose& X_EO, const Pose& X_EO_desired,
                          const Eigen::Matrix<double, 6, Eigen::Dynamic>& eJe) {
  CheckPoseArgument(X_EO, "X_EO");
  CheckPoseArgument(X_EO_desired, "X_EO_desired");
  if (eJe.cols() < 1 || !eJe.allFinite()) {
    std::ostringstream msg;
    msg << "PBVS law: eJe: expected a finite 6 x n Jacobian with n >= 1, received 6 x "
        << eJe.cols() << (eJe.allFinite() ? "" : " with NaN or infinity");
    throw std::invalid_argument(msg.str());
  }
  const int n = static_cast<int>(eJe.cols());

  vpHomogeneousMatrix cdMc;  // ViSP's c = E, cd = E*
  ToVisp(DesiredToCurrentFlange(X_EO, X_EO_desired), &cdMc);
  impl_->s_translation.buildFrom(cdMc);
  impl_->s_theta_u.buildFrom(cdMc);

  vpMatrix eJe_visp(6, n);
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < n; ++c) eJe_visp[r][c] = eJe(r, c);
  }
  vpServo& task = impl_->task;
  task.set_eJe(eJe_visp);
  const vpColVector q_dot = task.computeControlLaw();

  PbvsStep step;
  step.q_dot.resize(n);
  for (int i = 0; i < n; ++i) step.q_dot[i] = q_dot[i];
  const vpColVector error = task.getError();
  for (int i = 0; i < 6; ++i) step.error[i] = error[i];
  const vpMatrix L = task.getInteractionMatrix();
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) step.interaction(r, c) = L[r][c];
  }
  // cVe = I, so the task Jacobian is L * eJe.
  step.task_jacobian = step.interaction * eJe;
  step.gain = task.lambda.getLastValue();
  return step;
}

}  // namespace pbvs
