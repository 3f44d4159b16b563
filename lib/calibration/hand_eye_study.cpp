#include "calibration/hand_eye_study.h"

#include <algorithm>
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
  if (!(outline_squares >= 0.0 && std::isfinite(outline_squares))) {
    throw std::invalid_argument("HandEyeStudyOptions.outline_squares: expected a finite number >= 0, received " +
                                std::to_string(outline_squares));
  }
  if (max_views < 3) {
    throw std::invalid_argument("HandEyeStudyOptions.max_views: expected >= 3, received " +
                                std::to_string(max_views));
  }
  if (solvers.empty()) {
    throw std::invalid_argument("HandEyeStudyOptions.solvers: expected at least one solver, received none");
  }
}

bool BoardOutlineInView(const PinholeCamera& camera, const CalibrationBoard& board,
                        const Pose& X_CO, double outline_squares) {
  const double w = outline_squares * board.spacing;
  const double x = (board.cols - 1) * board.spacing + w, y = (board.rows - 1) * board.spacing + w;
  // The image is convex and so is the outline's: its four corners decide.
  for (const Vector3& p_O : {Vector3(-w, -w, 0), Vector3(x, -w, 0), Vector3(-w, y, 0), Vector3(x, y, 0)}) {
    const Vector3 p_C = X_CO * p_O;
    if (p_C.z() <= PinholeCamera::kMinDepth || !camera.IsInImage(camera.Project(p_C))) return false;
  }
  return true;
}

double StudyPercentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  return values[static_cast<size_t>(std::lround(rank))];
}

double StudyRms(const std::vector<double>& values) {
  double sum = 0.0;
  for (const double v : values) sum += v * v;
  return values.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(values.size()));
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
  // The board lies flat, its centre at look_at_B, turned by board_yaw_deg about B's z.
  const Eigen::Matrix3Xd points_O = options.board.Points();
  const Vector3 centre_O = points_O.rowwise().mean();
  const Matrix3 R_BO = Eigen::AngleAxisd(options.board_yaw_deg * M_PI / 180.0, Vector3::UnitZ()).toRotationMatrix();
  const Pose X_BO = MakePose(R_BO, options.look_at_B - R_BO * centre_O);
  const PinholeCamera camera(intrinsics);

  HandEyeStudyResult result;
  result.views = n;
  for (const HandEyeSolver solver : options.solvers) result.solvers.push_back({solver, {}, {}, {}, {}, 0, ""});
  std::mt19937_64 random(options.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  HandEyeOptions calibration;
  calibration.min_samples = std::min(calibration.min_samples, n);
  calibration.refine = options.refine;
  const auto error_of = [&X_EC](const Pose& X, HandEyeStudyErrors* errors) {
    errors->position_mm.push_back(1e3 * (X.translation() - X_EC.translation()).norm());
    errors->angle_deg.push_back(RotationAngleBetween(X.linear(), X_EC.linear()) * 180.0 / M_PI);
  };
  for (int trial = 0; trial < options.trials; ++trial) {
    std::vector<HandEyeSample> samples;
    for (const PlannedView& view : views) {
      const Pose X_BE = arm.ForwardKinematics(view.q);
      const Pose X_CO = (X_BE * X_EC).inverse() * X_BO;
      if (!BoardOutlineInView(camera, options.board, X_CO, options.outline_squares)) continue;
      std::vector<Vector2> pixels;
      for (int k = 0; k < points_O.cols(); ++k) {
        pixels.push_back(camera.Project(X_CO * Vector3(points_O.col(k))) +
                         options.pixel_noise_px * Vector2(gauss(random), gauss(random)));
      }
      const std::optional<BoardPose> pose = EstimateBoardPose(pixels, options.board, intrinsics);
      if (pose) samples.push_back({X_BE, pose->X_CO, "view", pixels});
    }
    const int used = static_cast<int>(samples.size());
    result.min_samples = trial == 0 ? used : std::min(result.min_samples, used);
    result.max_samples = std::max(result.max_samples, used);
    for (HandEyeSolverStudy& study : result.solvers) {
      calibration.solver = study.solver;
      try {
        const HandEyeResult solved = CalibrateHandEye(samples, options.board, intrinsics, calibration);
        result.axis_spread_deg = solved.axis_spread_deg;
        error_of(solved.initial_X_EC, &study.initial);
        if (solved.refinement) {
          error_of(solved.X_EC, &study.refined);
          study.position_std_mm.push_back(1e3 * solved.refinement->position_std_norm);
          study.angle_std_deg.push_back(solved.refinement->angle_std_norm * 180.0 / M_PI);
        }
      } catch (const std::exception& e) {
        if (study.failures++ == 0) study.first_failure = e.what();
      }
    }
  }
  return result;
}

}  // namespace pbvs
