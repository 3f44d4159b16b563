#include "sim/closed_loop/feature_camera.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace pbvs {

void FeatureCameraOptions::Validate() const {
  const auto check = [](double value, const char* name) {
    if (!(std::isfinite(value) && value >= 0.0)) {
      std::ostringstream msg;
      msg << "feature camera " << name << ": expected a finite number >= 0 px, received " << value;
      throw std::invalid_argument(msg.str());
    }
  };
  check(pixel_noise_std, "pixel_noise_std");
  check(border_px, "border_px");
  check(min_gap_px, "min_gap_px");
}

FeatureCamera::FeatureCamera(const CameraIntrinsics& intrinsics, const Pose& X_EC,
                             const TargetConfig& target, const Pose& X_BO,
                             const FeatureCameraOptions& options, uint64_t seed)
    : camera_(intrinsics), X_EC_(X_EC), target_(target), X_BO_(X_BO), options_(options),
      rng_(seed) {
  options_.Validate();
  const size_t p = target_.labels.size();
  if (static_cast<size_t>(target_.points_O.cols()) != p || target_.dot_diameters.size() != p) {
    std::ostringstream msg;
    msg << "feature camera: expected " << p << " points and dot diameters, received "
        << target_.points_O.cols() << " and " << target_.dot_diameters.size();
    throw std::invalid_argument(msg.str());
  }
}

FeatureVisibility FeatureCamera::See(const Pose& X_BE) const {
  const int p = static_cast<int>(target_.labels.size());
  const Pose X_CO = (X_BE * X_EC_).inverse() * X_BO_;
  const CameraIntrinsics& k = camera_.intrinsics();
  FeatureVisibility seen;
  seen.uv_true.setConstant(2, p, std::numeric_limits<double>::quiet_NaN());
  seen.radius_px.setZero(p);
  seen.found.assign(p, false);
  for (int j = 0; j < p; ++j) {
    const Vector3 p_C = X_CO * target_.points_O.col(j);
    if (p_C.z() < PinholeCamera::kMinDepth) continue;
    seen.uv_true.col(j) = camera_.Project(p_C);
    // The disc's image radius, to first order (the larger focal length: the safe side).
    seen.radius_px[j] = std::max(k.px, k.py) * 0.5 * target_.dot_diameters[j] / p_C.z();
    seen.found[j] = camera_.IsInImage(seen.uv_true.col(j), seen.radius_px[j] + options_.border_px);
  }
  std::vector<bool> merged(p, false);
  for (int i = 0; i < p; ++i) {
    for (int j = i + 1; j < p; ++j) {
      if (!seen.uv_true.col(i).allFinite() || !seen.uv_true.col(j).allFinite()) continue;
      const double gap = (seen.uv_true.col(i) - seen.uv_true.col(j)).norm() -
                         seen.radius_px[i] - seen.radius_px[j];
      if (gap < options_.min_gap_px) merged[i] = merged[j] = true;
    }
  }
  for (int j = 0; j < p; ++j) seen.found[j] = seen.found[j] && !merged[j];
  return seen;
}

FeatureFrame FeatureCamera::Capture(int64_t utime, int64_t image_seq, const Pose& X_BE) {
  const FeatureVisibility seen = See(X_BE);
  std::normal_distribution<double> noise(0.0, 1.0);
  FeatureFrame frame;
  frame.utime = utime;
  frame.publish_utime = utime;
  frame.image_seq = image_seq;
  for (size_t j = 0; j < target_.labels.size(); ++j) {
    ImageFeature feature;
    feature.label = target_.labels[j];
    feature.found = seen.found[j];
    // Drawn for every feature, so one feature's noise does not depend on the others' fate.
    const Vector2 n(noise(rng_), noise(rng_));
    if (feature.found) {
      feature.uv = seen.uv_true.col(static_cast<int>(j)) + options_.pixel_noise_std * n;
    }
    frame.features.push_back(feature);
  }
  return frame;
}

}  // namespace pbvs
