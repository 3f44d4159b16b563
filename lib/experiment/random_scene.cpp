#include "experiment/random_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "config/option_checks.h"

namespace pbvs {
namespace {

// The camera sim's plate under a dot is this many dot diameters across (its default
// plate_scale, config/camera_sim.yaml): the features must be apart by their plates.
constexpr double kPlateScale = 1.5;
constexpr int kMaxDraws = 1000;

// RequireOption with this file's prefix.
void Require(bool ok, const char* field, const std::string& expected, double received) {
  RequireOption(ok, std::string("random target ") + field, expected, received);
}

}  // namespace

void RandomTargetOptions::Validate() const {
  Require(min_features >= 3, "min_features", "an integer >= 3", min_features);
  Require(max_features >= min_features, "max_features", "an integer >= min_features",
          max_features);
  Require(std::isfinite(min_extent) && min_extent > 0.0, "min_extent", "a length > 0 m",
          min_extent);
  Require(std::isfinite(max_extent) && max_extent >= min_extent, "max_extent",
          "a length >= min_extent", max_extent);
  Require(std::isfinite(max_height) && max_height >= 0.0, "max_height", "a length >= 0 m",
          max_height);
  Require(std::isfinite(min_depth) && min_depth >= 0.0, "min_depth", "a length >= 0 m",
          min_depth);
  Require(std::isfinite(min_dot_diameter) && min_dot_diameter > 0.0, "min_dot_diameter",
          "a length > 0 m", min_dot_diameter);
  Require(std::isfinite(max_dot_diameter) && max_dot_diameter >= min_dot_diameter,
          "max_dot_diameter", "a length >= min_dot_diameter", max_dot_diameter);
  Require(std::isfinite(dot_clearance) && dot_clearance >= 0.0, "dot_clearance",
          "a length >= 0 m", dot_clearance);
}

TargetConfig RandomTarget(const RandomTargetOptions& options, std::mt19937_64* rng) {
  options.Validate();
  std::uniform_int_distribution<int> count(options.min_features, options.max_features);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int p = count(*rng);
  double extent = options.min_extent + (options.max_extent - options.min_extent) * unit(*rng);

  TargetConfig target;
  target.labels.resize(p);
  std::iota(target.labels.begin(), target.labels.end(), 1);
  target.origin_label = 1;
  target.axis_label = 2;
  target.plane_label = 3;
  // Distinct sizes, so a blob tracker can rank them; which feature gets which is random.
  target.dot_diameters.resize(p);
  for (int j = 0; j < p; ++j) {
    target.dot_diameters[j] =
        options.min_dot_diameter +
        (p > 1 ? (options.max_dot_diameter - options.min_dot_diameter) * j / (p - 1) : 0.0);
  }
  std::shuffle(target.dot_diameters.begin(), target.dot_diameters.end(), *rng);

  for (int draw = 0; draw < kMaxDraws; ++draw) {
    // Many features in a small square may not fit apart: widen it by 10 % every 100 draws.
    if (draw > 0 && draw % 100 == 0) extent *= 1.1;
    Eigen::Matrix2Xd xy(2, p);
    for (int j = 0; j < p; ++j) xy.col(j) = extent * Eigen::Vector2d(unit(*rng), unit(*rng));
    // Into the frame the first three define: origin at 0, axis feature on +x, plane on +y.
    const Eigen::Vector2d x_axis = xy.col(1) - xy.col(0);
    if (x_axis.norm() < 0.3 * extent) continue;
    const Eigen::Vector2d u = x_axis.normalized();
    Eigen::Matrix2d R;
    R << u.x(), u.y(), -u.y(), u.x();
    Eigen::Matrix2Xd xy_O = R * (xy.colwise() - xy.col(0));
    if (std::abs(xy_O(1, 2)) < 0.2 * extent) continue;  // the plane feature too near the axis
    if (xy_O(1, 2) < 0.0) xy_O.row(1) *= -1.0;           // the mirror image puts it on +y
    bool apart = true;
    for (int i = 0; i < p && apart; ++i) {
      for (int j = i + 1; j < p && apart; ++j) {
        const double needed = 0.5 * kPlateScale *
                                  (target.dot_diameters[i] + target.dot_diameters[j]) +
                              options.dot_clearance;
        const Eigen::Vector2d d = (xy_O.col(i) - xy_O.col(j)).cwiseAbs();
        apart = d.x() >= needed || d.y() >= needed;
      }
    }
    if (!apart) continue;
    target.points_O.setZero(3, p);
    target.points_O.topRows<2>() = xy_O;
    for (int j = 3; j < p; ++j) {
      target.points_O(2, j) =
          -options.min_depth + (options.max_height + options.min_depth) * unit(*rng);
    }
    return target;
  }
  throw std::runtime_error("random target: cannot place " + std::to_string(p) +
                           " features apart within " + std::to_string(extent) + " m in " +
                           std::to_string(kMaxDraws) + " draws");
}

Eigen::Vector4d ViewFootprint(const CameraIntrinsics& intrinsics, const Pose& X_BC,
                              double plane_height) {
  const PinholeCamera camera(intrinsics);
  Eigen::Vector4d box(std::numeric_limits<double>::infinity(),
                      -std::numeric_limits<double>::infinity(),
                      std::numeric_limits<double>::infinity(),
                      -std::numeric_limits<double>::infinity());
  const double w = intrinsics.width - 1.0, h = intrinsics.height - 1.0;
  for (const Vector2& corner : {Vector2(0, 0), Vector2(w, 0), Vector2(0, h), Vector2(w, h)}) {
    const Vector3 ray_B = X_BC.linear() * camera.Ray(corner);
    const double s = (plane_height - X_BC.translation().z()) / ray_B.z();
    if (!(std::isfinite(s) && s > 0.0)) {
      throw std::domain_error("view footprint: an image corner's ray does not reach z_B = " +
                              std::to_string(plane_height) + " m");
    }
    const Vector3 p_B = X_BC.translation() + s * ray_B;
    box[0] = std::min(box[0], p_B.x());
    box[1] = std::max(box[1], p_B.x());
    box[2] = std::min(box[2], p_B.y());
    box[3] = std::max(box[3], p_B.y());
  }
  return box;
}

Pose DesiredPoseAbove(const TargetConfig& target, const CameraIntrinsics& intrinsics,
                      const Pose& X_EC, double fill) {
  if (!(fill > 0.0 && fill <= 1.0)) {
    throw std::invalid_argument("desired pose: fill: expected a share in (0, 1], received " +
                                std::to_string(fill));
  }
  const Eigen::Matrix3Xd& points = target.points_O;
  const Vector3 centroid = points.rowwise().mean();
  // R_CO = Rx(pi): x_C = x_O, y_C = -y_O, z_C = -z_O (looking down on the target).
  const Matrix3 R_CO = Vector3(1.0, -1.0, -1.0).asDiagonal();
  // The image's central share in u and v, about the principal point where the centroid lands.
  const double u_lo = 0.5 * intrinsics.width * (1.0 - fill), u_hi = 0.5 * intrinsics.width * (1.0 + fill);
  const double v_lo = 0.5 * intrinsics.height * (1.0 - fill),
               v_hi = 0.5 * intrinsics.height * (1.0 + fill);
  const auto needed_depth = [](double offset, double focal, double lo, double centre,
                               double hi) {
    // centre + focal * offset / z within [lo, hi].
    if (offset > 0.0) return focal * offset / std::max(hi - centre, 1e-9);
    if (offset < 0.0) return focal * -offset / std::max(centre - lo, 1e-9);
    return 0.0;
  };
  double camera_height = centroid.z() + 0.01;  // in O, above every point
  for (int j = 0; j < points.cols(); ++j) {
    const Vector3 d = R_CO * (points.col(j) - centroid);  // in C, up to the depth
    const double depth = std::max(
        needed_depth(d.x(), intrinsics.px, u_lo, intrinsics.u0, u_hi),
        needed_depth(d.y(), intrinsics.py, v_lo, intrinsics.v0, v_hi));
    camera_height = std::max(camera_height, points(2, j) + depth);
  }
  const Vector3 p_OC(centroid.x(), centroid.y(), camera_height);
  const Pose X_CO = MakePose(R_CO, -(R_CO * p_OC));
  return X_EC * X_CO;
}

}  // namespace pbvs
