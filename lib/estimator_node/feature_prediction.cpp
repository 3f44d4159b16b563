#include "estimator_node/feature_prediction.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pbvs {
namespace {

void RequireNonNegative(double value, const char* name) {
  if (!std::isfinite(value) || value < 0.0) {
    std::ostringstream msg;
    msg << "feature prediction: " << name << ": expected a finite number >= 0, received " << value;
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

void FeaturePredictionOptions::Validate() const {
  RequireNonNegative(sigma_multiplier, "sigma_multiplier");
  RequireNonNegative(margin_px, "margin_px");
  RequireNonNegative(min_half_size_px, "min_half_size_px");
  RequireNonNegative(max_half_size_px, "max_half_size_px");
  if (max_half_size_px < min_half_size_px || max_half_size_px <= 0.0) {
    std::ostringstream msg;
    msg << "feature prediction: max_half_size_px: expected > 0 and >= min_half_size_px ("
        << min_half_size_px << "), received " << max_half_size_px;
    throw std::invalid_argument(msg.str());
  }
}

namespace {

void RequireOnePerPoint(const Eigen::Matrix3Xd& points_O,
                        const std::vector<Matrix3>& point_covariances,
                        const std::vector<int>& labels, const std::vector<double>& feature_radii) {
  const size_t p = static_cast<size_t>(points_O.cols());
  if (labels.size() != p || feature_radii.size() != p ||
      (!point_covariances.empty() && point_covariances.size() != p)) {
    std::ostringstream msg;
    msg << "feature prediction: expected " << p << " labels, radii and (unless none) point "
        << "covariances, received " << labels.size() << ", " << feature_radii.size() << " and "
        << point_covariances.size();
    throw std::invalid_argument(msg.str());
  }
}

// Projects the model points through the pose EKF already propagated to the next frame.
FeaturePrediction ProjectAhead(const PoseEkf& ahead, const Eigen::Matrix3Xd& points_O,
                               const std::vector<Matrix3>& point_covariances,
                               const std::vector<int>& labels,
                               const std::vector<double>& feature_radii,
                               const FeaturePredictionOptions& options) {
  const size_t p = static_cast<size_t>(points_O.cols());
  const PoseMeasurementModel& model = ahead.measurement_model();
  const PinholeCamera& camera = model.camera();
  const Pose X_CO = model.X_CE() * ahead.X_EO();
  const Matrix3 R_CO = X_CO.linear();
  const double r = ahead.options().pixel_std * ahead.options().pixel_std;
  const double focal_px = std::max(camera.intrinsics().px, camera.intrinsics().py);

  FeaturePrediction prediction;
  prediction.features.resize(p);
  std::vector<int> in_front;
  for (size_t j = 0; j < p; ++j) {
    prediction.features[j].label = labels[j];
    const Vector3 p_C = X_CO * points_O.col(static_cast<Eigen::Index>(j));
    if (!p_C.allFinite()) prediction.finite = false;
    if (p_C.z() >= PinholeCamera::kMinDepth) in_front.push_back(static_cast<int>(j));
  }
  if (in_front.empty()) return prediction;
  Eigen::VectorXd predicted;
  Eigen::MatrixXd H;
  model.PredictWithJacobian(ahead.state(), points_O, in_front, &predicted, &H);
  const PoseCovariance& P = ahead.covariance();
  for (size_t k = 0; k < in_front.size(); ++k) {
    const int j = in_front[k];
    const Vector3 p_C = X_CO * points_O.col(j);
    const auto H_j = H.middleRows<2>(2 * static_cast<Eigen::Index>(k));
    Eigen::Matrix2d S = H_j * P * H_j.transpose() + r * Eigen::Matrix2d::Identity();
    if (options.include_model_covariance && !point_covariances.empty()) {
      const Eigen::Matrix<double, 2, 3> J = camera.ProjectJacobian(p_C) * R_CO;
      S += J * point_covariances[j] * J.transpose();
    }
    ImageFeature& feature = prediction.features[j];
    feature.uv = predicted.segment<2>(2 * static_cast<Eigen::Index>(k));
    feature.std_px = S.diagonal().cwiseMax(0.0).cwiseSqrt();
    const double radius_px = focal_px * std::max(feature_radii[j], 0.0) / p_C.z();
    for (int axis = 0; axis < 2; ++axis) {
      feature.window_half_size[axis] = std::clamp(
          options.sigma_multiplier * feature.std_px[axis] + radius_px + options.margin_px,
          options.min_half_size_px, options.max_half_size_px);
    }
    const bool finite = feature.uv.allFinite() && feature.std_px.allFinite() &&
                        feature.window_half_size.allFinite();
    if (!finite) prediction.finite = false;
    feature.found = finite && camera.IsInImage(feature.uv);
    if (feature.found) ++prediction.num_in_view;
  }
  return prediction;
}

}  // namespace

FeaturePrediction PredictFeatures(const PoseEkf& pose_ekf, double dt,
                                  const Eigen::Matrix3Xd& points_O,
                                  const std::vector<Matrix3>& point_covariances,
                                  const std::vector<int>& labels,
                                  const std::vector<double>& feature_radii,
                                  const FeaturePredictionOptions& options) {
  RequireOnePerPoint(points_O, point_covariances, labels, feature_radii);
  PoseEkf ahead = pose_ekf;  // x = A2 x, P = A2 P A2^T + Q (section IV)
  ahead.Predict(dt);
  return ProjectAhead(ahead, points_O, point_covariances, labels, feature_radii, options);
}

FeaturePrediction PredictFeaturesWithEgoMotion(
    const PoseEkf& pose_ekf, double dt, const Pose& X_EpredEnow, const Eigen::Matrix3Xd& points_O,
    const std::vector<Matrix3>& point_covariances, const std::vector<int>& labels,
    const std::vector<double>& feature_radii, const FeaturePredictionOptions& options) {
  RequireOnePerPoint(points_O, point_covariances, labels, feature_radii);
  PoseEkf ahead = pose_ekf;  // x = f(x, X_{E_pred E_now}) + dt Wdot, P = F P F^T + Q
  ahead.PredictWithEgoMotion(dt, X_EpredEnow);
  return ProjectAhead(ahead, points_O, point_covariances, labels, feature_radii, options);
}

}  // namespace pbvs
