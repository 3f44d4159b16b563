#include "estimation/core/pose_from_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "geometry/chi_square.h"

namespace pbvs {

std::optional<PoseFromModel> SolvePoseFromModel(const PinholeCamera& camera, const Pose& X_EC,
                                                const Eigen::Matrix3Xd& points_O,
                                                const std::vector<double>& point_std_m,
                                                const Eigen::Matrix2Xd& uv_px,
                                                const std::vector<bool>& found, double pixel_std,
                                                std::string* why) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  std::vector<double> model_std;
  for (int j = 0; j < points_O.cols() && j < static_cast<int>(found.size()); ++j) {
    if (!found[static_cast<std::size_t>(j)] || !points_O.col(j).allFinite() ||
        !uv_px.col(j).allFinite()) {
      continue;
    }
    object.emplace_back(points_O(0, j), points_O(1, j), points_O(2, j));
    image.emplace_back(uv_px(0, j), uv_px(1, j));
    model_std.push_back(j < static_cast<int>(point_std_m.size()) ? point_std_m[static_cast<std::size_t>(j)] : 0.0);
  }
  const int n = static_cast<int>(object.size());
  if (n < 4) {
    *why = "pose from the model: expected at least 4 found features, received " + std::to_string(n);
    return std::nullopt;
  }
  const CameraIntrinsics& k = camera.intrinsics();
  const cv::Matx33d K(k.px, 0.0, k.u0, 0.0, k.py, k.v0, 0.0, 0.0, 1.0);
  // SQPnP is meant to be global, but with four noisy points it lands in a wrong minimum now
  // and then (one view in eight in the tests): every solver OpenCV has that needs no guess
  // gives a start, each is refined, and the smallest reprojection error wins.
  cv::Mat rvec, tvec;
  double best = std::numeric_limits<double>::infinity();
  std::string failures;
  std::vector<std::pair<cv::Mat, cv::Mat>> starts;
  for (const int method : {cv::SOLVEPNP_SQPNP, cv::SOLVEPNP_EPNP, cv::SOLVEPNP_ITERATIVE,
                           cv::SOLVEPNP_AP3P}) {
    if (method == cv::SOLVEPNP_AP3P && n != 4) continue;  // exactly 4: all its solutions
    try {
      std::vector<cv::Mat> rs, ts;
      cv::solvePnPGeneric(object, image, K, cv::noArray(), rs, ts, false,
                          static_cast<cv::SolvePnPMethod>(method));
      for (std::size_t i = 0; i < rs.size() && i < ts.size(); ++i) starts.emplace_back(rs[i], ts[i]);
    } catch (const cv::Exception& e) {
      failures = e.what();
    }
  }
  for (auto& [r, t] : starts) {
    try {
      cv::solvePnPRefineLM(object, image, K, cv::noArray(), r, t);
    } catch (const cv::Exception& e) {
      failures = e.what();
      continue;
    }
    std::vector<cv::Point2d> projected;
    cv::projectPoints(object, r, t, K, cv::noArray(), projected);
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const cv::Point2d d = projected[static_cast<std::size_t>(i)] - image[static_cast<std::size_t>(i)];
      sum += d.dot(d);
    }
    if (sum < best) {
      best = sum;
      rvec = r;
      tvec = t;
    }
  }
  if (rvec.empty()) {
    *why = "pose from the model: no PnP solver found a pose" +
           (failures.empty() ? std::string() : " (OpenCV: " + failures + ")");
    return std::nullopt;
  }
  cv::Matx33d R_cv;
  cv::Rodrigues(rvec, R_cv);
  Eigen::Matrix3d R_CO;
  cv::cv2eigen(cv::Mat(R_cv), R_CO);
  const Eigen::Vector3d p_CO(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  Pose X_CO = Pose::Identity();
  X_CO.linear() = R_CO;
  X_CO.translation() = p_CO;
  PoseFromModel result;
  double sum_squared = 0.0;
  double chi2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p_C = X_CO * Eigen::Vector3d(object[i].x, object[i].y, object[i].z);
    if (!(p_C.z() > 0.0)) {
      *why = "pose from the model: a model point ends behind the camera";
      return std::nullopt;
    }
    const double u = k.u0 + k.px * p_C.x() / p_C.z();
    const double v = k.v0 + k.py * p_C.y() / p_C.z();
    const double r2 = (u - image[i].x) * (u - image[i].x) + (v - image[i].y) * (v - image[i].y);
    const double projected_std = std::max(k.px, k.py) * model_std[i] / p_C.z();
    sum_squared += r2;
    chi2 += r2 / (pixel_std * pixel_std + projected_std * projected_std);
  }
  result.num_used = n;
  result.reprojection_rms_px = std::sqrt(sum_squared / n);
  result.chi2 = chi2;
  // 2n measurements, 6 pose parameters; n = 4 leaves 2 degrees of freedom.
  result.chi2_limit = ChiSquareQuantile(2 * n - 6, kNormalQuantile999);
  if (!std::isfinite(result.chi2) || result.chi2 > result.chi2_limit) {
    std::ostringstream out;
    out << "pose from the model: reprojection RMS " << result.reprojection_rms_px << " px over "
        << n << " features, chi-square " << result.chi2 << " above its 0.999 limit "
        << result.chi2_limit << " at " << pixel_std << " px (the model or a label is wrong)";
    *why = out.str();
    return std::nullopt;
  }
  result.X_EO = X_EC * X_CO;
  return result;
}

}  // namespace pbvs
