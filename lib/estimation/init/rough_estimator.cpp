#include "estimation/init/rough_estimator.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "geometry/roll_pitch_yaw.h"
#include "target/target_frame.h"

namespace pbvs {
namespace {

Matrix3 RotationAboutZ(double angle) {
  return Eigen::AngleAxisd(angle, Vector3::UnitZ()).toRotationMatrix();
}

// Sum of squared pixel distances |s0 - s_hat| of section III.B for a rotation R_CO0 turned
// by `roll` about the optical axis.
double RollCost(const PinholeCamera& camera, const Eigen::Matrix2Xd& uv_px,
                const Eigen::Matrix3Xd& points_O, const Matrix3& R_CO0, const Vector3& p_CO,
                double roll) {
  const Matrix3 R_CO = RotationAboutZ(roll) * R_CO0;
  double cost = 0.0;
  for (int j = 0; j < points_O.cols(); ++j) {
    const Vector3 p_C = R_CO * points_O.col(j) + p_CO;
    if (p_C.z() < PinholeCamera::kMinDepth) return std::numeric_limits<double>::infinity();
    cost += (camera.Project(p_C) - uv_px.col(j)).squaredNorm();
  }
  return cost;
}

}  // namespace

void RoughEstimatorOptions::Validate() const {
  if (!std::isfinite(roll_step_deg) || roll_step_deg <= 0.0 || roll_step_deg > 90.0) {
    std::ostringstream msg;
    msg << "rough estimator: roll_step_deg: expected a number in (0, 90], received "
        << roll_step_deg;
    throw std::invalid_argument(msg.str());
  }
}

double TablePlaneDepth(const Pose& X_BC, double plane_height_B) {
  // The optical axis p_BC + s z_C meets z_B = height at s = (height - z_BC) / z_C.z.
  const double axis_z = X_BC.linear()(2, 2);
  const double s = (plane_height_B - X_BC.translation().z()) / axis_z;
  if (!std::isfinite(s) || s <= PinholeCamera::kMinDepth) {
    std::ostringstream msg;
    msg << "rough estimation: expected the optical axis to point at the table plane z_B = "
        << plane_height_B << " m, received a camera at height " << X_BC.translation().z()
        << " m with axis z component " << axis_z;
    throw std::domain_error(msg.str());
  }
  return s;
}

RoughEstimate EstimateRough(const PinholeCamera& camera, const TargetLayout& layout,
                            const Eigen::Matrix2Xd& uv_px, const Pose& X_EC, double depth,
                            const RoughEstimatorOptions& options) {
  options.Validate();
  if (uv_px.cols() != layout.num_points() || !uv_px.allFinite()) {
    std::ostringstream msg;
    msg << "rough estimation: expected " << layout.num_points()
        << " finite pixel positions, received " << uv_px.cols();
    throw std::invalid_argument(msg.str());
  }
  if (!std::isfinite(depth) || depth <= PinholeCamera::kMinDepth) {
    std::ostringstream msg;
    msg << "rough estimation: expected a plane depth h > 0, received " << depth;
    throw std::domain_error(msg.str());
  }
  const int p = layout.num_points();
  // Eq. (10): on a fronto-parallel plane at depth h, the features sit at h K^-1 [u v 1]; the
  // distances d_ij are h/f times the metric image distances.
  Eigen::Matrix3Xd points_plane_C(3, p);
  for (int j = 0; j < p; ++j) points_plane_C.col(j) = depth * camera.Ray(uv_px.col(j));

  // The target frame of these planar points (Fig. 3): gamma = atan2(y1 - y5, x1 - x5) turns
  // the image frame into X^I', and the +sin(beta) choice (eq. 7) fixes the sign of Y^O.
  // This gives the same model as the angles beta_1..beta_3 of the paper.
  const TargetFrame frame = EstablishTargetFrame(layout, points_plane_C);
  RoughEstimate estimate;
  estimate.points_O = frame.points_O;
  estimate.points_O.row(2).setZero();  // exactly planar, not merely to rounding
  estimate.depth = depth;

  // Eq. (11-13): the ray through the origin feature meets the plane at depth h.
  const Vector3 p_CO = points_plane_C.col(layout.origin_index());
  // Assumption (a2) leaves only the roll about the optical axis: R_CO = Rz(roll) R_CO0 with
  // the target plane facing the camera. R_CO0 keeps z_O along +z_C or flips it to -z_C as
  // the image's handedness demands (the frame above already says which).
  const Matrix3 R_CO0 = frame.X_AO.linear()(2, 2) > 0.0 ? Matrix3::Identity()
                                                         : Matrix3(Vector3(1, -1, -1).asDiagonal());
  const double step = options.roll_step_deg * M_PI / 180.0;
  const int num_steps = static_cast<int>(std::floor(360.0 / options.roll_step_deg + 1e-9));
  double best_roll = 0.0, best_cost = std::numeric_limits<double>::infinity();
  for (int i = 0; i < num_steps; ++i) {
    const double roll = -M_PI + i * step;
    const double cost = RollCost(camera, uv_px, estimate.points_O, R_CO0, p_CO, roll);
    if (cost < best_cost) {
      best_cost = cost;
      best_roll = roll;
    }
  }
  if (options.refine_roll) {
    // Golden-section search on [best - step, best + step]: the cost is smooth and unimodal
    // there for any target the grid resolves.
    const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
    double lo = best_roll - step, hi = best_roll + step;
    double x1 = hi - golden * (hi - lo), x2 = lo + golden * (hi - lo);
    double f1 = RollCost(camera, uv_px, estimate.points_O, R_CO0, p_CO, x1);
    double f2 = RollCost(camera, uv_px, estimate.points_O, R_CO0, p_CO, x2);
    while (hi - lo > 1e-12) {
      if (f1 < f2) {
        hi = x2, x2 = x1, f2 = f1;
        x1 = hi - golden * (hi - lo);
        f1 = RollCost(camera, uv_px, estimate.points_O, R_CO0, p_CO, x1);
      } else {
        lo = x1, x1 = x2, f1 = f2;
        x2 = lo + golden * (hi - lo);
        f2 = RollCost(camera, uv_px, estimate.points_O, R_CO0, p_CO, x2);
      }
    }
    const double refined = 0.5 * (lo + hi);
    const double refined_cost = RollCost(camera, uv_px, estimate.points_O, R_CO0, p_CO, refined);
    if (refined_cost < best_cost) {
      best_cost = refined_cost;
      best_roll = refined;
    }
  }
  const Pose X_CO = MakePose(RotationAboutZ(best_roll) * R_CO0, p_CO);
  estimate.X_EO = X_EC * X_CO;
  estimate.W_EO = PoseVectorFromPose(estimate.X_EO);
  estimate.reprojection_rms_px = std::sqrt(best_cost / p);
  return estimate;
}

}  // namespace pbvs
