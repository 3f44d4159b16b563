#include "estimation/model_ekf.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace pbvs {

void ModelEkfOptions::Validate() const {
  if (!std::isfinite(measurement_noise_scale) || measurement_noise_scale <= 0.0) {
    std::ostringstream msg;
    msg << "model EKF: measurement_noise_scale: expected a finite number > 0, received "
        << measurement_noise_scale;
    throw std::invalid_argument(msg.str());
  }
}

ModelEkf::ModelEkf(const TargetLayout& layout, const ModelEkfOptions& options)
    : layout_(layout), options_(options) {
  options_.Validate();
}

void ModelEkf::Initialize(const Eigen::VectorXd& beta_O, const Eigen::MatrixXd& P) {
  const int n = layout_.num_free();
  if (beta_O.size() != n || P.rows() != n || P.cols() != n) {
    std::ostringstream msg;
    msg << "model EKF: expected a model vector of " << n << " and a " << n << "x" << n
        << " covariance, received " << beta_O.size() << " and " << P.rows() << "x" << P.cols();
    throw std::invalid_argument(msg.str());
  }
  if (!beta_O.allFinite() || !P.allFinite()) {
    throw std::invalid_argument("model EKF: expected a finite initial model and covariance, "
                                "received NaN or infinity");
  }
  beta_ = beta_O;
  P_ = P;
  initialized_ = true;
  num_updates_ = 0;
}

ModelUpdateResult ModelEkf::Update(const ModelMeasurement& z) {
  if (!initialized_) throw std::logic_error("model EKF: Update before Initialize");
  // H_k = dF/dbeta_O at W_EO from eq. (8) (not the pose EKF's estimate).
  Eigen::MatrixXd H = ModelOutputJacobian(layout_, z.X_EO, z.point_indices);
  Eigen::VectorXd innovation =
      z.p_E - ModelOutput(layout_, z.X_EO, beta_, z.point_indices);
  Eigen::MatrixXd R = options_.measurement_noise_scale * z.covariance;
  if (options_.frame_noise) {
    // With the frame's noise in R_k, the residual components that the frame fixes (Y and Z
    // of the axis feature, Z of the plane feature, in O) are zero by construction and have
    // zero variance: S would be singular. Rotate each point's residual into O (orthogonal,
    // so the update is unchanged) and keep only the free components.
    const Eigen::MatrixXd R_full =
        options_.measurement_noise_scale * ModelResidualCovariance(layout_, z, beta_);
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
  // Joseph form: P = (I - KH) P (I - KH)^T + K R K^T, then symmetrise.
  const Eigen::MatrixXd I_KH = Eigen::MatrixXd::Identity(P_.rows(), P_.cols()) - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();
  P_ = (0.5 * (P_ + P_.transpose())).eval();  // eval: P_.transpose() aliases P_
  ++num_updates_;
  ModelUpdateResult result;
  result.innovation_rms = std::sqrt(innovation.squaredNorm() / innovation.size());
  result.nis = innovation.dot(S_ldlt.solve(innovation));
  result.dof = static_cast<int>(innovation.size());
  return result;
}

Eigen::Matrix3Xd ModelEkf::points_std() const {
  Eigen::VectorXd variances = P_.diagonal();
  return layout_.PointsFromModelVector(variances.cwiseMax(0.0).cwiseSqrt());
}

std::vector<Matrix3> ModelEkf::point_covariances() const {
  std::vector<Matrix3> covariances(static_cast<size_t>(layout_.num_points()), Matrix3::Zero());
  if (!initialized_) return covariances;
  // Row r of the stacked point vector [X_1 Y_1 Z_1 X_2 ...] is coordinate r % 3 of point
  // r / 3; beta_O entry a sits at row free_rows[a] (eq. 15).
  const std::vector<int>& rows = layout_.free_rows();
  for (size_t a = 0; a < rows.size(); ++a) {
    for (size_t b = 0; b < rows.size(); ++b) {
      if (rows[a] / 3 != rows[b] / 3) continue;
      covariances[static_cast<size_t>(rows[a] / 3)](rows[a] % 3, rows[b] % 3) =
          P_(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
    }
  }
  return covariances;
}

}  // namespace pbvs
