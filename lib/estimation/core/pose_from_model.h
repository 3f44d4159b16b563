#pragma once
// The target pose from one view and a known model (perspective-n-point), for re-acquiring
// the pose after a loss without throwing the model away (decoupled_estimator.h): the target
// is rigid, so the model learnt before the loss still holds. OpenCV's SQPnP (a global
// solution, no initial guess) then Levenberg-Marquardt on the reprojection error; the result
// is accepted only if its residuals are consistent with the pixel noise:
//   sum |r_i|^2 / pixel_std^2 <= chi-square(2n - 6, 0.999),
// so a wrong model or a mislabelled feature is refused rather than believed. Each residual's
// variance allows for the model's own uncertainty: pixel_std^2 + (f / Z_i)^2 s_i^2, with s_i
// the given standard deviation of point i (the estimator gives every point the model's
// largest: a model 0.3 mm off at 0.18 m is 1.3 px off).

#include <optional>
#include <string>
#include <vector>

#include "camera/pinhole_camera.h"
#include "geometry/pose.h"

namespace pbvs {

struct PoseFromModel {
  Pose X_EO = Pose::Identity();
  int num_used = 0;
  double reprojection_rms_px = 0.0;
  double chi2 = 0.0;        // sum of squared residuals over their variances
  double chi2_limit = 0.0;  // the 0.999 quantile it was judged against
};

// points_O: 3 x p; point_std_m: p (m; empty: an exact model); uv_px: 2 x p; found: p flags.
// Needs at least 4 found features (three leave up to four poses). nullopt, with *why saying
// why, if too few features, the solver fails, a point ends behind the camera, or the
// residuals are inconsistent.
std::optional<PoseFromModel> SolvePoseFromModel(const PinholeCamera& camera, const Pose& X_EC,
                                                const Eigen::Matrix3Xd& points_O,
                                                const std::vector<double>& point_std_m,
                                                const Eigen::Matrix2Xd& uv_px,
                                                const std::vector<bool>& found, double pixel_std,
                                                std::string* why);

}  // namespace pbvs
