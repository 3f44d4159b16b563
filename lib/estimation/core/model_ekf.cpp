#include "estimation/core/model_ekf.h"

#include "geometry/so3.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "estimation/core/midpoint.h"
#include "estimation/core/model_projection.h"

namespace pbvs {
namespace {

// The iterated update stops when a step changes no state entry by more than this (m or rad)
// or after kMaxIterations.
constexpr double kIterationTolerance = 1e-12;
constexpr int kMaxIterations = 10;
// The window's Gauss-Newton stops when step^T A step is below this: (1e-6 sigma)^2.
constexpr double kWindowStepTolerance = 1e-12;
// The start's guess stops counting once the pairs carry this much more information than it
// in every direction (their std at most a tenth of its): enough pairs that their own least
// squares is well posed. At 1 (merely outweighed) the first pair's least squares alone,
// from a start tens of degrees off, diverged in 2 of 200 random scenes.
constexpr double kGuessOutweighed = 100.0;
// The first window may grow to this many times relinearisation_window while the guess counts.
constexpr int kFirstWindowGrowth = 16;
// When it can grow no more, the guess is dropped all the same if the pairs carry at least its
// information in every direction (their own least squares is then posed, and the estimate
// it starts from has been regularised through kFirstWindowGrowth windows of pairs): folding
// the guess in would keep the rough start's pull for good (NEES/dof 12 in one of 40 scenes).
constexpr double kGuessDominated = 1.0;

void RequirePositive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0) {
    std::ostringstream msg;
    msg << "model EKF: " << name << ": expected a finite number > 0, received " << value;
    throw std::invalid_argument(msg.str());
  }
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
  if (relinearisation_window < 0) {
    throw std::invalid_argument(
        "model EKF: relinearisation_window: expected an integer >= 0 (0: off), received " +
        std::to_string(relinearisation_window));
  }
  if (noise_at_estimate && !estimate_target_pose) {
    throw std::invalid_argument(
        "model EKF: noise_at_estimate: expected estimate_target_pose: true with it (the "
        "prediction of a pair's points needs X_BO), received estimate_target_pose: false");
  }
  if (relinearisation_window > 0 && !estimate_target_pose) {
    throw std::invalid_argument(
        "model EKF: relinearisation_window: expected estimate_target_pose: true with it (the "
        "window re-solves the pairs in the base), received estimate_target_pose: false");
  }
}

ModelEkf::ModelEkf(const TargetLayout& layout, const ModelEkfOptions& options,
                   const PairNoiseModel* noise)
    : layout_(layout), options_(options), free_column_(3 * layout.num_points(), -1) {
  options_.Validate();
  if (noise != nullptr) {
    RequirePositive(noise->pixel_std, "pair noise model pixel_std");
    noise_ = *noise;
  }
  if (options_.noise_at_estimate && !noise_) {
    throw std::invalid_argument(
        "model EKF: noise_at_estimate: expected the pairs' noise model (camera and pixel "
        "std), received none");
  }
  const std::vector<int>& free_rows = layout_.free_rows();
  for (size_t i = 0; i < free_rows.size(); ++i) free_column_[free_rows[i]] = static_cast<int>(i);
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
  StartWindow(/*prior_is_guess=*/true);
  initialized_ = true;
  num_updates_ = 0;
}

void ModelEkf::StartWindow(bool prior_is_guess) {
  prior_is_guess_ = prior_is_guess;
  prior_dropped_ = false;
  window_.clear();
  if (options_.relinearisation_window == 0) return;
  anchor_beta_ = beta_;
  anchor_X_BO_ = X_BO_;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(P_);
  anchor_information_ = ldlt.solve(Eigen::MatrixXd::Identity(P_.rows(), P_.cols()));
  anchor_dx_ = Eigen::VectorXd::Zero(P_.rows());
}

ModelUpdateResult ModelEkf::Update(const ModelMeasurement& z, double noise_scale) {
  if (!initialized_) throw std::logic_error("model EKF: Update before Initialize");
  RequirePositive(noise_scale, "noise_scale");
  ModelUpdateResult result = !options_.estimate_target_pose ? UpdateInTargetFrame(z, noise_scale)
                              : options_.relinearisation_window > 0 ? UpdateInWindow(z, noise_scale)
                                                                    : UpdateInBase(z, noise_scale);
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

Eigen::MatrixXd ModelEkf::PairCovariance(const ModelMeasurement& z,
                                         const BasePointMeasurement& m,
                                         const Eigen::VectorXd& beta, const Pose& X_BO,
                                         double scale) const {
  Eigen::MatrixXd R = scale * m.covariance;
  if (!options_.noise_at_estimate) return R;
  const Eigen::Matrix3Xd points_O = layout_.PointsFromModelVector(beta);
  for (size_t k = 0; k < m.point_indices.size(); ++k) {
    const int row = static_cast<int>(3 * k);
    try {
      R.block<3, 3>(row, row) =
          scale * MidpointCovarianceAt(noise_->camera, z.X_BC_previous, z.X_BC_current,
                                       X_BO * points_O.col(m.point_indices[k]),
                                       noise_->pixel_std);
    } catch (const std::domain_error&) {
      // The estimate puts the point behind a camera (far off still): its own midpoint's R.
    }
  }
  return R;
}

ModelUpdateResult ModelEkf::UpdateInBase(const ModelMeasurement& z, double noise_scale) {
  const int n = layout_.num_free();
  const BasePointMeasurement measurement = BasePointMeasurementOf(z);
  const Eigen::MatrixXd R = PairCovariance(z, measurement, beta_, X_BO_,
                                           noise_scale * options_.measurement_noise_scale);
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

ModelUpdateResult ModelEkf::UpdateInWindow(const ModelMeasurement& z, double noise_scale) {
  const BasePointMeasurement measurement = BasePointMeasurementOf(z);
  const double scale = noise_scale * options_.measurement_noise_scale;
  const Eigen::MatrixXd R = PairCovariance(z, measurement, beta_, X_BO_, scale);
  ModelUpdateResult result;
  {
    // The innovation statistics against the current estimate and P, as an EKF would report
    // them (the chart of the current X_BO: delta = 0).
    const Eigen::MatrixXd H =
        BasePointOutputJacobian(layout_, X_BO_, beta_, measurement.point_indices);
    const Eigen::VectorXd residual =
        measurement.p_B - BasePointOutput(layout_, X_BO_, beta_, measurement.point_indices);
    const Eigen::LDLT<Eigen::MatrixXd> S_ldlt(H * P_ * H.transpose() + R);
    result.innovation_rms = std::sqrt(residual.squaredNorm() / residual.size());
    result.nis = residual.dot(S_ldlt.solve(residual));
    result.dof = static_cast<int>(residual.size());
  }
  WindowPair pair{measurement.point_indices, measurement.p_B, {}, z.X_BC_previous,
                  z.X_BC_current, scale};
  for (size_t k = 0; k < pair.point_indices.size(); ++k) {
    const int row = static_cast<int>(3 * k);
    pair.information.push_back(R.block<3, 3>(row, row).ldlt().solve(Matrix3::Identity()));
  }
  window_.push_back(std::move(pair));
  SolveWindow(kGuessOutweighed);
  // The first window is not folded while the start's guess still counts (folding would keep
  // its pull for good), up to kFirstWindowGrowth windows' worth of pairs.
  const int limit = prior_is_guess_ && !prior_dropped_
                        ? kFirstWindowGrowth * options_.relinearisation_window
                        : options_.relinearisation_window;
  if (static_cast<int>(window_.size()) >= limit) {
    if (prior_is_guess_ && !prior_dropped_) SolveWindow(kGuessDominated);
    if (options_.noise_at_estimate) {
      // Each pair's R entered at the estimate of its own update, the first ones at the rough
      // start: before the window is summarised for good, every R is evaluated at the estimate
      // all of its pairs agree on, and the window solved again with them.
      const Eigen::Matrix3Xd points_O = layout_.PointsFromModelVector(beta_);
      for (WindowPair& w : window_) {
        for (size_t k = 0; k < w.point_indices.size(); ++k) {
          try {
            const Matrix3 C = w.scale * MidpointCovarianceAt(noise_->camera, w.X_BC_previous,
                                                             w.X_BC_current,
                                                             X_BO_ * points_O.col(w.point_indices[k]),
                                                             noise_->pixel_std);
            w.information[k] = C.ldlt().solve(Matrix3::Identity());
          } catch (const std::domain_error&) {
            // Behind a camera at the estimate: the pair keeps the R it entered with.
          }
        }
      }
      SolveWindow(kGuessOutweighed);
    }
    StartWindow(/*prior_is_guess=*/false);
  }
  return result;
}

void ModelEkf::SolveWindow(double guess_outweighed) {
  const int n = layout_.num_free();
  // Gauss-Newton on the window's MAP in the chart of its prior (anchor (+) dx):
  // (Lambda0 + sum H^T W H) step = -Lambda0 dx + sum H^T W r, from the current estimate.
  Eigen::VectorXd dx = anchor_dx_;
  Eigen::MatrixXd A;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const Eigen::VectorXd beta = anchor_beta_ + dx.head(n);
    const TargetPoseDelta delta = dx.tail<6>();
    const Pose X_BO = PerturbTargetPose(anchor_X_BO_, delta);
    const Eigen::MatrixXd chart = ChartJacobian(n, delta);
    Eigen::MatrixXd A_local;
    Eigen::VectorXd b_local;
    AccumulateWindow(beta, X_BO, &A_local, &b_local);
    A = chart.transpose() * A_local * chart;
    Eigen::VectorXd b = chart.transpose() * b_local;
    // The start (rough or midpoint) is a guess to linearise around, not a measurement: its
    // prior only regularises the first window until the pairs carry guess_outweighed times
    // its information in every direction (the generalised eigenvalues of the pairs' information
    // against the prior's); from then on the window is the pairs' own least squares, so that
    // exact data end exact and the covariance is the data's alone. After the first window
    // the prior is the posterior of real pairs and always counts.
    if (prior_is_guess_ && !prior_dropped_ && iteration == 0) {
      const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dominance(
          A, anchor_information_, Eigen::EigenvaluesOnly);
      prior_dropped_ = dominance.info() == Eigen::Success &&
                       dominance.eigenvalues().minCoeff() >= guess_outweighed;
    }
    if (!prior_is_guess_ || !prior_dropped_) {
      A += anchor_information_;
      b -= anchor_information_ * dx;
    }
    const Eigen::VectorXd step = A.ldlt().solve(b);
    dx += step;
    // Converged once the step is below a millionth of the estimate's std in every direction
    // (its Mahalanobis length under A): statistically nothing is left to gain.
    if (step.dot(A * step) < kWindowStepTolerance) break;
  }
  anchor_dx_ = dx;
  const TargetPoseDelta delta = dx.tail<6>();
  beta_ = anchor_beta_ + dx.head(n);
  X_BO_ = PerturbTargetPose(anchor_X_BO_, delta);
  // The window's posterior covariance, carried to the chart of the new X_BO.
  const Eigen::MatrixXd T = ChartJacobian(n, delta);
  P_ = T * A.ldlt().solve(Eigen::MatrixXd::Identity(n + 6, n + 6)) * T.transpose();
  P_ = (0.5 * (P_ + P_.transpose())).eval();
}

void ModelEkf::AccumulateWindow(const Eigen::VectorXd& beta, const Pose& X_BO,
                                Eigen::MatrixXd* A, Eigen::VectorXd* b) const {
  // For point j: H_j = R_BO [E_j | G_j], E_j selecting its free coordinates and
  // G_j = [-[p_O,j]x | I] (base_point_measurement.h), so with M_j = R_BO^T W_j R_BO and
  // s_j = R_BO^T W_j r_j: H_j^T W_j H_j = [E_j | G_j]^T M_j [E_j | G_j], H_j^T W_j r_j =
  // [E_j | G_j]^T s_j.
  const int n = layout_.num_free();
  const Matrix3 R_BO = X_BO.linear();
  const Vector3 p_BO = X_BO.translation();
  const Eigen::Matrix3Xd points_O = layout_.PointsFromModelVector(beta);
  *A = Eigen::MatrixXd::Zero(n + 6, n + 6);
  *b = Eigen::VectorXd::Zero(n + 6);
  for (const WindowPair& pair : window_) {
    for (size_t k = 0; k < pair.point_indices.size(); ++k) {
      const int j = pair.point_indices[k];
      const Vector3 p_O = points_O.col(j);
      const Matrix3 M = R_BO.transpose() * pair.information[k] * R_BO;
      const Vector3 r = pair.p_B.segment<3>(static_cast<int>(3 * k)) - (R_BO * p_O + p_BO);
      const Vector3 s = R_BO.transpose() * (pair.information[k] * r);
      Eigen::Matrix<double, 3, 6> G;
      G << -Skew(p_O), Matrix3::Identity();
      const Eigen::Matrix<double, 3, 6> MG = M * G;
      A->bottomRightCorner<6, 6>().noalias() += G.transpose() * MG;
      b->tail<6>().noalias() += G.transpose() * s;
      for (int a = 0; a < 3; ++a) {
        const int ca = free_column_[static_cast<size_t>(3 * j + a)];
        if (ca < 0) continue;
        (*b)[ca] += s[a];
        A->block<1, 6>(ca, n) += MG.row(a);
        A->block<6, 1>(n, ca) += MG.row(a).transpose();
        for (int c = 0; c < 3; ++c) {
          const int cc = free_column_[static_cast<size_t>(3 * j + c)];
          if (cc >= 0) (*A)(ca, cc) += M(a, c);
        }
      }
    }
  }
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
