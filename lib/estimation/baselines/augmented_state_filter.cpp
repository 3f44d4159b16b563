#include "estimation/baselines/augmented_state_filter.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "estimation/core/image_update.h"
#include "estimation/core/model_projection.h"
#include "estimation/core/pose_process_model.h"
#include "geometry/roll_pitch_yaw.h"

namespace pbvs {

Eigen::VectorXd AugmentedTransition(const Eigen::VectorXd& x, double dt,
                                    const std::optional<Pose>& X_EkEkm1, Eigen::MatrixXd* F) {
  if (x.size() < kPoseStateSize) {
    std::ostringstream msg;
    msg << "augmented transition: expected a state of at least " << kPoseStateSize
        << " entries, received " << x.size();
    throw std::invalid_argument(msg.str());
  }
  if (!std::isfinite(dt) || dt < 0.0) {
    std::ostringstream msg;
    msg << "augmented transition: expected dt >= 0 s, received " << dt;
    throw std::invalid_argument(msg.str());
  }
  const PoseState x_pose = x.head<kPoseStateSize>();
  PoseCovariance F_pose;
  Eigen::VectorXd x_next = x;  // beta_O: A1 = I
  if (X_EkEkm1) {
    x_next.head<kPoseStateSize>() = EgoMotionTransition(x_pose, *X_EkEkm1, dt, &F_pose);
  } else {
    F_pose = PoseTransitionMatrix(dt);
    x_next.head<kPoseStateSize>() = F_pose * x_pose;
  }
  F->setIdentity(x.size(), x.size());
  F->topLeftCorner<kPoseStateSize, kPoseStateSize>() = F_pose;
  return x_next;
}

AugmentedStateFilter::AugmentedStateFilter(const PinholeCamera& camera, const TargetLayout& layout,
                                           const Pose& X_EC, const PoseEkfOptions& options)
    : measurement_model_(camera, X_EC),
      layout_(layout),
      options_(options),
      x_(Eigen::VectorXd::Zero(kPoseStateSize + layout.num_free())),
      P_(Eigen::MatrixXd::Identity(kPoseStateSize + layout.num_free(),
                                   kPoseStateSize + layout.num_free())) {
  options_.Validate();
}

void AugmentedStateFilter::Initialize(const PoseVector& W_EO, const Eigen::VectorXd& beta_O,
                                      double model_std, const PoseVector& W_EO_dot) {
  const int n = layout_.num_free();
  if (beta_O.size() != n) {
    std::ostringstream msg;
    msg << "augmented-state EKF: expected a model vector of " << n << " entries, received "
        << beta_O.size();
    throw std::invalid_argument(msg.str());
  }
  if (!W_EO.allFinite() || !W_EO_dot.allFinite() || !beta_O.allFinite() ||
      !std::isfinite(model_std) || model_std <= 0.0) {
    std::ostringstream msg;
    msg << "augmented-state EKF: expected a finite start and a model_std > 0, received "
        << "model_std " << model_std
        << (W_EO.allFinite() && W_EO_dot.allFinite() && beta_O.allFinite() ? ""
                                                                           : " and NaN or inf");
    throw std::invalid_argument(msg.str());
  }
  x_.resize(kPoseStateSize + n);
  x_.head<kPoseStateSize>() = PoseStateFrom(W_EO, W_EO_dot);
  x_.tail(n) = beta_O;
  P_ = Eigen::MatrixXd::Zero(kPoseStateSize + n, kPoseStateSize + n);
  for (int i = 0; i < 6; ++i) {
    const double pose_std = i < 3 ? options_.initial_position_std : options_.initial_angle_std;
    const double rate_std =
        i < 3 ? options_.initial_linear_rate_std : options_.initial_angular_rate_std;
    P_(PositionIndexOf(i), PositionIndexOf(i)) = pose_std * pose_std;
    P_(RateIndexOf(i), RateIndexOf(i)) = rate_std * rate_std;
  }
  P_.bottomRightCorner(n, n).diagonal().setConstant(model_std * model_std);
  initialized_ = true;
}

void AugmentedStateFilter::Predict(double dt) {
  if (!initialized_) throw std::logic_error("augmented-state EKF: Predict before Initialize");
  Propagate(dt, std::nullopt);
}

void AugmentedStateFilter::PredictWithEgoMotion(double dt, const Pose& X_EkEkm1) {
  if (!initialized_) {
    throw std::logic_error("augmented-state EKF: PredictWithEgoMotion before Initialize");
  }
  Propagate(dt, X_EkEkm1);
}

void AugmentedStateFilter::Propagate(double dt, const std::optional<Pose>& X_EkEkm1) {
  Eigen::MatrixXd F;
  x_ = AugmentedTransition(x_, dt, X_EkEkm1, &F);
  // Only the pose block is driven by noise (white acceleration); F carries the pose-model
  // cross-covariance F_pose P_xb along unchanged in beta.
  P_ = F * P_ * F.transpose();
  P_.topLeftCorner<kPoseStateSize, kPoseStateSize>() +=
      PoseProcessCovariance(dt, options_.process_noise);
}

PoseUpdateResult AugmentedStateFilter::Update(const Eigen::Matrix2Xd& uv_px,
                                              const std::vector<bool>& found) {
  if (!initialized_) throw std::logic_error("augmented-state EKF: Update before Initialize");
  const int p = layout_.num_points();
  if (uv_px.cols() != p || static_cast<int>(found.size()) != p) {
    std::ostringstream msg;
    msg << "augmented-state EKF update: expected " << p << " features, received " << uv_px.cols()
        << " positions and " << found.size() << " flags";
    throw std::invalid_argument(msg.str());
  }
  const PoseState x_pose = pose_state();
  const Eigen::Matrix3Xd points_O = this->points_O();
  const Pose X_CO = measurement_model_.X_CE() * PoseFromVector(PoseVectorOf(x_pose));
  const int n = layout_.num_free();
  const ImageUpdateOptions update{options_.pixel_std, options_.min_features, options_.gate_chi2};
  // H = [dG/dx_pose, dG/dbeta_O] at the a priori state.
  const auto predict = [&](const std::vector<int>& used, Eigen::VectorXd* predicted,
                           Eigen::MatrixXd* H) {
    Eigen::MatrixXd H_pose;
    measurement_model_.PredictWithJacobian(x_pose, points_O, used, predicted, &H_pose);
    H->resize(H_pose.rows(), kPoseStateSize + n);
    H->leftCols<kPoseStateSize>() = H_pose;
    H->rightCols(n) =
        ModelProjectionJacobian(measurement_model_.camera(), layout_, X_CO, points_O, used);
  };
  const auto no_allowances = [](const std::vector<int>&) { return std::vector<Eigen::Matrix2d>(); };
  return GatedImageUpdate(uv_px, UsableFeatures(uv_px, found, X_CO, points_O), update, predict,
                          no_allowances, &x_, &P_);
}

PoseVector AugmentedStateFilter::pose_std() const {
  PoseVector s;
  for (int i = 0; i < 6; ++i) s[i] = std::sqrt(P_(PositionIndexOf(i), PositionIndexOf(i)));
  return s;
}

Eigen::MatrixXd AugmentedStateFilter::model_covariance() const {
  const int n = layout_.num_free();
  return P_.bottomRightCorner(n, n);
}

}  // namespace pbvs
