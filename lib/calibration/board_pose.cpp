#include "calibration/board_pose.h"

#include <cmath>

#include <opencv2/calib3d.hpp>

namespace pbvs {

std::optional<BoardPose> EstimateBoardPose(const std::vector<Vector2>& points,
                                           const CalibrationBoard& board,
                                           const CameraIntrinsics& intrinsics) {
  const Eigen::Matrix3Xd board_points = board.Points();
  if (static_cast<Eigen::Index>(points.size()) != board_points.cols() || points.size() < 4) {
    return std::nullopt;
  }
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> pixels;
  for (int k = 0; k < board_points.cols(); ++k) {
    object.emplace_back(board_points(0, k), board_points(1, k), 0.0);
    pixels.emplace_back(points[static_cast<size_t>(k)].x(), points[static_cast<size_t>(k)].y());
  }
  const cv::Matx33d K(intrinsics.px, 0, intrinsics.u0, 0, intrinsics.py, intrinsics.v0, 0, 0, 1);
  cv::Vec3d rvec, tvec;
  if (!cv::solvePnP(object, pixels, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_ITERATIVE)) {
    return std::nullopt;
  }
  std::vector<cv::Point2d> projected;
  cv::projectPoints(object, rvec, tvec, K, cv::noArray(), projected);
  double sq = 0.0;
  for (size_t k = 0; k < projected.size(); ++k) {
    const cv::Point2d d = projected[k] - pixels[k];
    sq += d.x * d.x + d.y * d.y;
  }
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  Matrix3 R_CO;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R_CO(r, c) = R(r, c);
  }
  return BoardPose{MakePose(R_CO, Vector3(tvec[0], tvec[1], tvec[2])),
                   std::sqrt(sq / (2.0 * static_cast<double>(projected.size())))};
}

}  // namespace pbvs
