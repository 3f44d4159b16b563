#include "estimation/core/pose_ekf.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "estimation/core/image_update.h"
#include "estimation/core/model_projection.h"
#include "geometry/roll_pitch_yaw.h"

namespace pbvs {
namespace {

void RequirePositive(double value, const char* name, bool allow_zero = false) {
  if (!std::isfinite(value) || value < 0.0 || (!allow_zero && value == 0.0)) {
    std::ostringstream msg;
    msg << "pose EKF: " << name << ": expected a finite number " << (allow_zero ? ">=" : ">")
        << " 0, received " << value;
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

void PoseEkfOptions::Validate() const {
  RequirePositive(pixel_std, "pixel_std");
  process_noise.Validate();
  RequirePositive(initial_position_std, "initial_position_std");
  RequirePositive(initial_angle_std, "initial_angle_std");
  RequirePositive(initial_linear_rate_std, "initial_linear_rate_std");
  RequirePositive(initial_angular_rate_std, "initial_angular_rate_std");
  RequirePositive(gate_chi2, "gate_chi2", true);
  RequirePositive(still_translation, "still_translation", true);
  RequirePositive(still_rotation, "still_rotation", true);
  if (min_features < 3) {
    std::ostringstream msg;
    msg << "pose EKF: min_features: expected >= 3 (6 pose unknowns), received " << min_features;
    throw std::invalid_argument(msg.str());
  }
}

PoseEkf::PoseEkf(const PinholeCamera& camera, const Pose& X_EC, const PoseEkfOptions& options)
    : measurement_model_(camera, X_EC), options_(options) {
  options_.Validate();
}

void PoseEkf::Initialize(const PoseVector& W_EO, const PoseVector& W_EO_dot) {
  PoseCovariance P = PoseCovariance::Zero();
  for (int i = 0; i < 6; ++i) {
    const double pose_std = i < 3 ? options_.initial_position_std : options_.initial_angle_std;
    const double rate_std =
        i < 3 ? options_.initial_linear_rate_std : options_.initial_angular_rate_std;
    P(PositionIndexOf(i), PositionIndexOf(i)) = pose_std * pose_std;
    P(RateIndexOf(i), RateIndexOf(i)) = rate_std * rate_std;
  }
  Initialize(PoseStateFrom(W_EO, W_EO_dot), P);
}

void PoseEkf::Initialize(const PoseState& x, const PoseCovariance& P) {
  if (!x.allFinite() || !P.allFinite()) {
    throw std::invalid_argument(
        "pose EKF: expected a finite initial state and covariance, "
        "received NaN or infinity");
  }
  x_ = x;
  P_ = P;
  initialized_ = true;
}

void PoseEkf::Predict(double dt) {
  if (!initialized_) throw std::logic_error("pose EKF: Predict before Initialize");
  if (!std::isfinite(dt) || dt < 0.0) {
    std::ostringstream msg;
    msg << "pose EKF: prediction step: expected dt >= 0 s, received " << dt;
    throw std::invalid_argument(msg.str());
  }
  const PoseCovariance A = PoseTransitionMatrix(dt);
  x_ = A * x_;
  P_ = A * P_ * A.transpose() + PoseProcessCovariance(dt, options_.process_noise);
}

void PoseEkf::PredictWithEgoMotion(double dt, const Pose& X_EkEkm1) {
  if (!initialized_) throw std::logic_error("pose EKF: PredictWithEgoMotion before Initialize");
  PoseCovariance F;
  x_ = EgoMotionTransition(x_, X_EkEkm1, dt, &F);
  P_ = F * P_ * F.transpose() + PoseProcessCovariance(dt, options_.process_noise);
}

void PoseEkf::PredictStill(const Pose& X_EkEkm1) {
  if (!initialized_) throw std::logic_error("pose EKF: PredictStill before Initialize");
  // The rates are zero while the arm is still: drop them (and their correlation with the
  // pose) first, so that dt = 0 below moves the pose by the flange motion alone. Zeroing
  // rows and columns of a covariance keeps it positive semi-definite.
  for (int i = 0; i < 6; ++i) {
    x_[RateIndexOf(i)] = 0.0;
    P_.row(RateIndexOf(i)).setZero();
    P_.col(RateIndexOf(i)).setZero();
  }
  PoseCovariance F;
  x_ = EgoMotionTransition(x_, X_EkEkm1, 0.0, &F);
  P_ = F * P_ * F.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
}

void PoseEkf::ReleaseRates() {
  if (!initialized_) throw std::logic_error("pose EKF: ReleaseRates before Initialize");
  for (int i = 0; i < 6; ++i) {
    const double rate_std =
        i < 3 ? options_.initial_linear_rate_std : options_.initial_angular_rate_std;
    P_.row(RateIndexOf(i)).setZero();
    P_.col(RateIndexOf(i)).setZero();
    P_(RateIndexOf(i), RateIndexOf(i)) = rate_std * rate_std;
  }
}

PoseUpdateResult PoseEkf::Update(const Eigen::Matrix2Xd& uv_px, const std::vector<bool>& found,
                                 const Eigen::Matrix3Xd& points_O,
                                 const std::vector<Matrix3>& point_covariances, bool apply_gate) {
  if (!initialized_) throw std::logic_error("pose EKF: Update before Initialize");
  const int p = static_cast<int>(points_O.cols());
  if (uv_px.cols() != p || static_cast<int>(found.size()) != p) {
    std::ostringstream msg;
    msg << "pose EKF update: expected " << p << " features (the model's), received " << uv_px.cols()
        << " positions and " << found.size() << " flags";
    throw std::invalid_argument(msg.str());
  }
  if (!point_covariances.empty() && static_cast<int>(point_covariances.size()) != p) {
    std::ostringstream msg;
    msg << "pose EKF update: expected no point covariances or " << p << ", received "
        << point_covariances.size();
    throw std::invalid_argument(msg.str());
  }
  // A feature whose model point the current pose puts behind the camera has no prediction
  // to compare with (a diverged pose): leave it out rather than fail.
  const Pose X_CO = measurement_model_.X_CE() * X_EO();
  const ImageUpdateOptions update{options_.pixel_std, options_.min_features,
                                  apply_gate ? options_.gate_chi2 : 0.0};
  const auto predict = [&](const std::vector<int>& used, Eigen::VectorXd* predicted,
                           Eigen::MatrixXd* H) {
    measurement_model_.PredictWithJacobian(x_, points_O, used, predicted, H);
  };
  // Each feature's gate is widened by the model's own uncertainty, where the caller has it.
  const auto allowances = [&](const std::vector<int>& used) {
    std::vector<Eigen::Matrix2d> widening;
    for (int k = 0; k < static_cast<int>(used.size()) && !point_covariances.empty(); ++k) {
      const Vector3 p_C = X_CO * points_O.col(used[k]);
      const Eigen::Matrix<double, 2, 3> J =
          measurement_model_.camera().ProjectJacobian(p_C) * X_CO.linear();
      widening.push_back(J * point_covariances[used[k]] * J.transpose());
    }
    return widening;
  };
  return GatedImageUpdate(uv_px, UsableFeatures(uv_px, found, X_CO, points_O), update, predict,
                          allowances, &x_, &P_);
}

PoseVector PoseEkf::pose_std() const {
  PoseVector s;
  for (int i = 0; i < 6; ++i) s[i] = std::sqrt(P_(PositionIndexOf(i), PositionIndexOf(i)));
  return s;
}

}  // namespace pbvs
