#include "calibration/hand_eye_study.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <Eigen/Geometry>

#include "calibration/board_pose.h"
#include "calibration/view_planner.h"

namespace pbvs {

void HandEyeStudyOptions::Validate() const {
  if (!(std::isfinite(pixel_noise_px) && pixel_noise_px >= 0.0)) {
    throw std::invalid_argument("HandEyeStudyOptions.pixel_noise_px: expected a std >= 0 px, received " +
                                std::to_string(pixel_noise_px));
  }
  if (trials < 1) {
    throw std::invalid_argument("HandEyeStudyOptions.trials: expected >= 1, received " +
                                std::to_string(trials));
  }
  if (max_views < 3) {
    throw std::invalid_argument("HandEyeStudyOptions.max_views: expected >= 3, received " +
                                std::to_string(max_views));
  }
}

HandEyeStudyResult RunHandEyeStudy(const SerialArm& arm, const CameraIntrinsics& intrinsics,
                                   const Pose& X_EC, const JointVector& q_seed,
                                   const HandEyeStudyOptions& options) {
  options.Validate();
  const std::vector<PlannedView> planned = PlanCalibrationViews(arm, X_EC, options.look_at_B, q_seed, options.plan);
  if (planned.size() < 3) {
    throw std::runtime_error("fewer than 3 reachable views of the point " +
                             std::to_string(options.look_at_B.x()) + ", " +
                             std::to_string(options.look_at_B.y()) + ", " +
                             std::to_string(options.look_at_B.z()) + " m");
  }
  // Views spread evenly over the plan (it lists them tilt by tilt, azimuth by azimuth).
  const int n = std::min<int>(options.max_views, static_cast<int>(planned.size()));
  std::vector<PlannedView> views;
  for (int i = 0; i < n; ++i) {
    views.push_back(planned[static_cast<size_t>(
        std::lround(static_cast<double>(i) * (planned.size() - 1) / std::max(1, n - 1)))]);
  }
  // The board lies flat, its centre at look_at_B, its axes along the base's.
  const Eigen::Matrix3Xd points_O = options.board.Points();
  const Vector3 centre_O = points_O.rowwise().mean();
  const Pose X_BO = MakePose(Matrix3::Identity(), options.look_at_B - centre_O);
  const PinholeCamera camera(intrinsics);

  HandEyeStudyResult result;
  result.views = n;
  std::mt19937_64 random(options.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  HandEyeOptions solver;
  solver.min_samples = std::min(solver.min_samples, n);
  for (int trial = 0; trial < options.trials; ++trial) {
    std::vector<HandEyeSample> samples;
    for (const PlannedView& view : views) {
      const Pose X_BE = arm.ForwardKinematics(view.q);
      const Pose X_CO = (X_BE * X_EC).inverse() * X_BO;
      std::vector<Vector2> pixels;
      bool visible = true;
      for (int k = 0; k < points_O.cols(); ++k) {
        const Vector3 p_C = X_CO * Vector3(points_O.col(k));
        if (p_C.z() <= PinholeCamera::kMinDepth) {
          visible = false;
          break;
        }
        Vector2 uv = camera.Project(p_C);
        uv += options.pixel_noise_px * Vector2(gauss(random), gauss(random));
        visible = visible && camera.IsInImage(uv);
        pixels.push_back(uv);
      }
      if (!visible) continue;
      const std::optional<BoardPose> pose = EstimateBoardPose(pixels, options.board, intrinsics);
      if (pose) samples.push_back({X_BE, pose->X_CO, "view"});
    }
    try {
      const HandEyeResult solved = CalibrateHandEye(samples, solver);
      result.position_error_mm.push_back(
          1e3 * (solved.X_EC.translation() - X_EC.translation()).norm());
      result.angle_error_deg.push_back(
          Eigen::AngleAxisd(solved.X_EC.linear().transpose() * X_EC.linear()).angle() * 180.0 /
          M_PI);
    } catch (const std::exception&) {
      ++result.failures;
    }
  }
  return result;
}

}  // namespace pbvs
