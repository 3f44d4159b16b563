#include "control/pbvs_law.h"

#include "geometry/so3.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/SVD>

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
  CheckRigid(X, std::string("PBVS law: ") + name);
}

// Moore-Penrose pseudo-inverse by SVD; singular values below 1e-9 of the largest count as
// zero (the directions a 5-joint arm lacks).
Eigen::MatrixXd PseudoInverse(const Eigen::MatrixXd& A) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  const double threshold = 1e-9 * (sigma.size() > 0 ? sigma[0] : 0.0);
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(sigma.size());
  for (int i = 0; i < sigma.size(); ++i) {
    if (sigma[i] > threshold) inverse[i] = 1.0 / sigma[i];
  }
  return svd.matrixV() * inverse.asDiagonal() * svd.matrixU().transpose();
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

PbvsLaw::PbvsLaw(const PbvsLawOptions& options)
    : impl_(std::make_unique<Impl>()), options_(options) {
  const PbvsGain& gain = options.gain;
  CheckPoseArgument(options.X_ES, "X_ES");
  if (!(std::isfinite(options.align_before_approach) && options.align_before_approach >= 0.0)) {
    std::ostringstream msg;
    msg << "PBVS law align_before_approach: expected an angle >= 0 rad, received "
        << options.align_before_approach;
    throw std::invalid_argument(msg.str());
  }
  const vpFeatureTranslation::vpFeatureTranslationRepresentationType translation =
      options.translation == PbvsTranslationFeature::kTargetPoint ? vpFeatureTranslation::cMo
                                                                  : vpFeatureTranslation::cdMc;
  impl_->s_translation.setFeatureTranslationType(translation);
  impl_->s_translation_desired.setFeatureTranslationType(translation);
  gain.Validate();
  vpServo& task = impl_->task;
  task.setServo(vpServo::EYEINHAND_L_cVe_eJe);
  // L at the current features: the exact derivative of e, so the step is Gauss-Newton.
  task.setInteractionMatrixType(vpServo::CURRENT, vpServo::PSEUDO_INVERSE);
  // vpServo's "camera" is the servo frame S: cVe carries the flange's twist into it.
  vpHomogeneousMatrix sMe;
  ToVisp(options.X_ES.inverse(Eigen::Isometry), &sMe);
  task.set_cVe(vpVelocityTwistMatrix(sMe));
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
                          const Eigen::Matrix<double, 6, Eigen::Dynamic>& eJe,
                          const Vector3& p_OP) {
  CheckPoseArgument(X_EO, "X_EO");
  CheckPoseArgument(X_EO_desired, "X_EO_desired");
  if (!p_OP.allFinite()) {
    throw std::invalid_argument("PBVS law: p_OP: expected a finite point (m), received NaN");
  }
  if (eJe.cols() < 1 || !eJe.allFinite()) {
    std::ostringstream msg;
    msg << "PBVS law: eJe: expected a finite 6 x n Jacobian with n >= 1, received 6 x "
        << eJe.cols() << (eJe.allFinite() ? "" : " with NaN or infinity");
    throw std::invalid_argument(msg.str());
  }
  const int n = static_cast<int>(eJe.cols());

  // ViSP's c = S, cd = S*, o = P.
  const Pose X_SE = options_.X_ES.inverse(Eigen::Isometry);
  vpHomogeneousMatrix cdMc;
  ToVisp(X_SE * DesiredToCurrentFlange(X_EO, X_EO_desired) * options_.X_ES, &cdMc);
  impl_->s_theta_u.buildFrom(cdMc);
  if (options_.translation == PbvsTranslationFeature::kTargetPoint) {
    Pose X_OP = Pose::Identity();
    X_OP.translation() = p_OP;
    vpHomogeneousMatrix cMo, cdMo;
    const Pose X_SP = X_SE * X_EO * X_OP;
    Pose X_SdP = X_SE * X_EO_desired * X_OP;
    const double angle = Eigen::AngleAxisd(
        (X_SE * DesiredToCurrentFlange(X_EO, X_EO_desired) * options_.X_ES).linear()).angle();
    if (options_.align_before_approach > 0.0 && angle > options_.align_before_approach &&
        X_SdP.translation().norm() > 0.0) {
      X_SdP.translation() *= X_SP.translation().norm() / X_SdP.translation().norm();
    }
    ToVisp(X_SP, &cMo);
    ToVisp(X_SdP, &cdMo);
    impl_->s_translation.buildFrom(cMo);
    impl_->s_translation_desired.buildFrom(cdMo);
  } else {
    impl_->s_translation.buildFrom(cdMc);
  }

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
  // The task Jacobian L * cVe * eJe.
  Matrix6 cVe = Matrix6::Zero();
  const vpVelocityTwistMatrix cVe_visp = task.get_cVe();
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) cVe(r, c) = cVe_visp[r][c];
  }
  step.task_jacobian = step.interaction * cVe * eJe;
  step.gain = task.lambda.getLastValue();
  const Eigen::MatrixXd& J = step.task_jacobian;
  if (options_.priority == PbvsPriority::kNone) {
    step.reducible_error = -J * step.q_dot / step.gain;
    return step;
  }
  const Eigen::MatrixXd J_t = J.topRows<3>(), J_r = J.bottomRows<3>();
  const Eigen::MatrixXd J_t_pinv = PseudoInverse(J_t);
  const Eigen::VectorXd q1 = J_t_pinv * step.error.head<3>();
  const Eigen::MatrixXd P_t = Eigen::MatrixXd::Identity(n, n) - J_t_pinv * J_t;
  const Eigen::MatrixXd J_rP = J_r * P_t;
  const Eigen::MatrixXd J_rP_pinv = PseudoInverse(J_rP);
  const Eigen::Vector3d rotation_left = step.error.tail<3>() - J_r * q1;
  step.q_dot = -step.gain * (q1 + J_rP_pinv * rotation_left);
  // What the whole step (q_dot / lambda) takes out of e.
  step.reducible_error = -J * step.q_dot / step.gain;
  return step;
}

}  // namespace pbvs
