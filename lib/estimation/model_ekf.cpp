#include "estimation/model_ekf.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "estimation/model_projection.h"

namespace pbvs {
namespace {

// The iterated update stops when a step changes no state entry by more than this (m or rad)
// or after kMaxIterations.
constexpr double kIterationTolerance = 1e-12;
constexpr int kMaxIterations = 10;

void RequirePositive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0) {
    std::ostringstream msg;
    msg << "model EKF: " << name << ": expected a finite number > 0, received " << value;
    throw std::invalid_argument(msg.str());
  }
}

Matrix3 Skew(const Vector3& v) {
  Matrix3 S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

// The right Jacobian of SO(3): Exp(omega + d) = Exp(omega) Exp(Jr(omega) d) to first order.
Matrix3 RightJacobian(const Vector3& omega) {
  const double angle = omega.norm();
  const Matrix3 W = Skew(omega);
  if (angle < 1e-8) return Matrix3::Identity() - 0.5 * W;
  return Matrix3::Identity() - (1.0 - std::cos(angle)) / (angle * angle) * W +
         (angle - std::sin(angle)) / (angle * angle * angle) * W * W;
}

// d(local perturbation at X0 (+) delta) / d(delta): with X0 (+) (delta + d) =
// (X0 (+) delta) (+) (T d), T = [Jr(omega) 0; 0 Exp(omega)^T] (the translation is
// perturbed in O, which turns by Exp(omega)). Acts on the last 6 state entries.
Eigen::MatrixXd ChartJacobian(int num_free, const TargetPoseDelta& delta) {
  const Vector3 omega = delta.segment<3>(kDeltaOmega);
  const double angle = omega.norm();
  const Matrix3 Exp = angle > 0.0 ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix()
                                  : Matrix3::Identity();
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(num_free + 6, num_free + 6);
  T.block<3, 3>(num_free + kDeltaOmega, num_free + kDeltaOmega) = RightJacobian(omega);
  T.block<3, 3>(num_free + kDeltaTranslation, num_free + kDeltaTranslation) = Exp.transpose();
  return T;
}

}  // namespace

void ModelEkfOptions::Validate() const {
  RequirePositive(measurement_noise_scale, "measurement_noise_scale");
  RequirePositive(initial_target_position_std, "initial_target_position_std");
  RequirePositive(initial_target_angle_std, "initial_target_angle_std");
}

ModelEkf::ModelEkf(const TargetLayout& layout, const ModelEkfOptions& options)
    : layout_(layout), options_(options) {
  options_.Validate();
}

void ModelEkf::Initialize(const Eigen::VectorXd& beta_O, const Eigen::MatrixXd& P) {
  if (options_.estimate_target_pose) {
    throw std::logic_error(
        "model EKF: estimate_target_pose needs the start's target pose X_BO to initialise");
  }
  Initialize(beta_O, P, Pose::Identity());
}

void ModelEkf::Initialize(const Eigen::VectorXd& beta_O, const Eigen::MatrixXd& P,
                          const Pose& X_BO) {
  const int n = layout_.num_free();
  if (beta_O.size() != n || P.rows() != n || P.cols() != n) {
    std::ostringstream msg;
    msg << "model EKF: expected a model vector of " << n << " and a " << n << "x" << n
        << " covariance, received " << beta_O.size() << " and " << P.rows() << "x" << P.cols();
    throw std::invalid_argument(msg.str());
  }
  if (!beta_O.allFinite() || !P.allFinite() || !X_BO.matrix().allFinite()) {
    throw std::invalid_argument(
        "model EKF: expected a finite initial model, covariance and "
        "target pose, received NaN or infinity");
  }
  beta_ = beta_O;
  X_BO_ = X_BO;
  if (options_.estimate_target_pose) {
    // The start's pose and model come from the same image but their errors are not
    // modelled jointly: the prior treats them as independent.
    P_ = Eigen::MatrixXd::Zero(n + 6, n + 6);
    P_.topLeftCorner(n, n) = P;
    const double angle_var = options_.initial_target_angle_std * options_.initial_target_angle_std;
    const double position_var =
        options_.initial_target_position_std * options_.initial_target_position_std;
    P_.block<3, 3>(n + kDeltaOmega, n + kDeltaOmega) = angle_var * Matrix3::Identity();
    P_.block<3, 3>(n + kDeltaTranslation, n + kDeltaTranslation) =
        position_var * Matrix3::Identity();
  } else {
    P_ = P;
  }
  initialized_ = true;
  num_updates_ = 0;
}

ModelUpdateResult ModelEkf::Update(const ModelMeasurement& z, double noise_scale) {
  if (!initialized_) throw std::logic_error("model EKF: Update before Initialize");
  RequirePositive(noise_scale, "noise_scale");
  ModelUpdateResult result = options_.estimate_target_pose ? UpdateInBase(z, noise_scale)
                                                           : UpdateInTargetFrame(z, noise_scale);
  P_ = (0.5 * (P_ + P_.transpose())).eval();  // eval: P_.transpose() aliases P_
  ++num_updates_;
  return result;
}

ModelUpdateResult ModelEkf::UpdateInTargetFrame(const ModelMeasurement& z, double noise_scale) {
  if (!z.has_frame) {
    throw std::invalid_argument(
        "model EKF: expected a measurement with the eq. (8) frame (origin, axis and plane "
        "features in both views), received one without");
  }
  const double scale = noise_scale * options_.measurement_noise_scale;
  // H_k = dF/dbeta_O at W_EO from eq. (8) (not the pose EKF's estimate).
  Eigen::MatrixXd H = ModelOutputJacobian(layout_, z.X_EO, z.point_indices);
  Eigen::VectorXd innovation = z.p_E - ModelOutput(layout_, z.X_EO, beta_, z.point_indices);
  Eigen::MatrixXd R = scale * z.covariance;
  if (options_.frame_noise) {
    // With the frame's noise in R_k, the residual components that the frame fixes (Y and Z
    // of the axis feature, Z of the plane feature, in O) are zero by construction and have
    // zero variance: S would be singular. Rotate each point's residual into O (orthogonal,
    // so the update is unchanged) and keep only the free components.
    const Eigen::MatrixXd R_full = scale * ModelResidualCovariance(layout_, z, beta_);
    const Matrix3 R_OE = z.X_EO.linear().transpose();
    const std::vector<int>& free_rows = layout_.free_rows();
    std::vector<int> rows;
    for (size_t k = 0; k < z.point_indices.size(); ++k) {
      for (int axis = 0; axis < 3; ++axis) {
        const int row = 3 * z.point_indices[k] + axis;
        if (std::find(free_rows.begin(), free_rows.end(), row) != free_rows.end()) {
          rows.push_back(static_cast<int>(3 * k) + axis);
        }
      }
    }
    const int m = static_cast<int>(z.point_indices.size());
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(static_cast<int>(rows.size()), 3 * m);
    for (size_t r = 0; r < rows.size(); ++r) {
      const int k = rows[r] / 3, axis = rows[r] % 3;
      T.block<1, 3>(static_cast<int>(r), 3 * k) = R_OE.row(axis);
    }
    innovation = T * innovation;
    H = T * H;
    R = T * R_full * T.transpose();
  }
  const Eigen::MatrixXd PHt = P_ * H.transpose();
  const Eigen::MatrixXd S = H * PHt + R;
  const Eigen::LDLT<Eigen::MatrixXd> S_ldlt(S);
  const Eigen::MatrixXd K = S_ldlt.solve(PHt.transpose()).transpose();
  beta_ += K * innovation;
  // Joseph form: P = (I - KH) P (I - KH)^T + K R K^T.
  const Eigen::MatrixXd I_KH = Eigen::MatrixXd::Identity(P_.rows(), P_.cols()) - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();
  ModelUpdateResult result;
  result.innovation_rms = std::sqrt(innovation.squaredNorm() / innovation.size());
  result.nis = innovation.dot(S_ldlt.solve(innovation));
  result.dof = static_cast<int>(innovation.size());
  return result;
}

ModelUpdateResult ModelEkf::UpdateInBase(const ModelMeasurement& z, double noise_scale) {
  const int n = layout_.num_free();
  const BasePointMeasurement measurement = BasePointMeasurementOf(z);
  const Eigen::MatrixXd R = noise_scale * options_.measurement_noise_scale * measurement.covariance;
  // Iterated EKF in the chart of the prior (beta0, X0 (+) delta): dx = [beta - beta0; delta],
  // dx_{i+1} = K_i (z - h(x_i) + H_i dx_i) with H_i = dh/d(dx) at x_i, the local Jacobian
  // (base_point_measurement.h) times the chart's (ChartJacobian).
  const Eigen::VectorXd beta0 = beta_;
  const Pose X0 = X_BO_;
  Eigen::VectorXd dx = Eigen::VectorXd::Zero(n + 6);
  Eigen::MatrixXd H, K;
  ModelUpdateResult result;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const Eigen::VectorXd beta = beta0 + dx.head(n);
    const TargetPoseDelta delta = dx.tail<6>();
    const Pose X_BO = PerturbTargetPose(X0, delta);
    H = BasePointOutputJacobian(layout_, X_BO, beta, measurement.point_indices) *
        ChartJacobian(n, delta);
    const Eigen::VectorXd residual =
        measurement.p_B - BasePointOutput(layout_, X_BO, beta, measurement.point_indices);
    const Eigen::MatrixXd PHt = P_ * H.transpose();
    const Eigen::LDLT<Eigen::MatrixXd> S_ldlt(H * PHt + R);
    K = S_ldlt.solve(PHt.transpose()).transpose();
    if (iteration == 0) {
      // The innovation statistics of the prior, as an EKF would report them.
      result.innovation_rms = std::sqrt(residual.squaredNorm() / residual.size());
      result.nis = residual.dot(S_ldlt.solve(residual));
      result.dof = static_cast<int>(residual.size());
    }
    const Eigen::VectorXd next = K * (residual + H * dx);
    const double step = (next - dx).cwiseAbs().maxCoeff();
    dx = next;
    if (step < kIterationTolerance) break;
  }
  const TargetPoseDelta delta = dx.tail<6>();
  beta_ = beta0 + dx.head(n);
  X_BO_ = PerturbTargetPose(X0, delta);
  // Joseph form in the prior's chart, then carried to the chart of the new X_BO (the reset
  // of an error-state filter).
  const Eigen::MatrixXd I_KH = Eigen::MatrixXd::Identity(n + 6, n + 6) - K * H;
  const Eigen::MatrixXd P_prior_chart = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();
  const Eigen::MatrixXd T = ChartJacobian(n, delta);
  P_ = T * P_prior_chart * T.transpose();
  return result;
}

Eigen::MatrixXd ModelEkf::covariance() const {
  const int n = layout_.num_free();
  if (P_.rows() < n) return P_;
  return P_.topLeftCorner(n, n);
}

Eigen::Matrix<double, 6, 6> ModelEkf::target_pose_covariance() const {
  const int n = layout_.num_free();
  if (!options_.estimate_target_pose || P_.rows() != n + 6) {
    return Eigen::Matrix<double, 6, 6>::Zero();
  }
  return P_.bottomRightCorner<6, 6>();
}

Eigen::Matrix3Xd ModelEkf::points_std() const {
  Eigen::VectorXd variances = covariance().diagonal();
  return layout_.PointsFromModelVector(variances.cwiseMax(0.0).cwiseSqrt());
}

std::vector<Matrix3> ModelEkf::point_covariances() const {
  if (!initialized_) {
    return std::vector<Matrix3>(static_cast<size_t>(layout_.num_points()), Matrix3::Zero());
  }
  return PointCovariancesOf(layout_, covariance());
}

}  // namespace pbvs
