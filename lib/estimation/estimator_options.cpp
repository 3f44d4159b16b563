#include "estimation/estimator_options.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pbvs {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

void RequirePositive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0) {
    std::ostringstream msg;
    msg << "estimator: " << name << ": expected a finite number > 0, received " << value;
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

void EstimatorOptions::Validate() const {
  if (!std::isfinite(target_plane_height)) {
    throw std::invalid_argument(
        "estimator: target_plane_height: expected a finite "
        "number, received NaN or infinity");
  }
  rough.Validate();
  pose_ekf.Validate();
  model_ekf.Validate();
  nis_monitor.Validate();
  if (model_update_interval < 1) {
    std::ostringstream msg;
    msg << "estimator: model_update_interval: expected >= 1 frame, received "
        << model_update_interval;
    throw std::invalid_argument(msg.str());
  }
  if (!std::isfinite(overlapping_pairs_noise_scale) || overlapping_pairs_noise_scale < 1.0) {
    std::ostringstream msg;
    msg << "estimator: overlapping_pairs_noise_scale: expected a finite number >= 1, "
           "received "
        << overlapping_pairs_noise_scale;
    throw std::invalid_argument(msg.str());
  }
  RequirePositive(min_parallax_deg, "min_parallax_deg");
  RequirePositive(init_min_parallax_deg, "init_min_parallax_deg");
  RequirePositive(rough_initial_model_std, "rough_initial_model_std");
  RequirePositive(midpoint_initial_model_std, "midpoint_initial_model_std");
  RequirePositive(model_converged_std, "model_converged_std");
  RequirePositive(lost_timeout, "lost_timeout");
}

StartOptions StartOptionsOf(const EstimatorOptions& options) {
  StartOptions start;
  start.method = options.initialization;
  start.target_plane_height = options.target_plane_height;
  start.rough = options.rough;
  start.pixel_std = options.pose_ekf.pixel_std;
  start.min_parallax = options.init_min_parallax_deg * kDegToRad;
  start.rough_model_std = options.rough_initial_model_std;
  start.midpoint_model_std = options.midpoint_initial_model_std;
  return start;
}

}  // namespace pbvs
