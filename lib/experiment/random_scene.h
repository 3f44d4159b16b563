#pragma once
// Random scenes for the studies that test the system beyond the scene its configs were
// written for: targets of p features (layouts other than the paper's), placements of a
// target anywhere the camera sees it from the arm's home pose, and the desired pose a user
// would choose for such a target (the camera straight above it, the target filling a set
// share of the image).

#include <random>

#include "camera/pinhole_camera.h"
#include "config/target_config.h"
#include "geometry/pose.h"

namespace pbvs {

struct RandomTargetOptions {
  int min_features = 4;       // p, >= 3
  int max_features = 8;       // p, >= min_features
  double min_extent = 0.04;   // m, side of the square the features spread over...
  double max_extent = 0.08;   // m, ...drawn uniformly in [min, max] (widened if they do not
                              // fit apart)
  double max_height = 0.03;   // m, features other than the frame's stand up to this above
  double min_depth = 0.015;   //    or this below the frame's plane (m, >= 0)
  double min_dot_diameter = 0.005;  // m, dot sizes spread over [min, max]
  double max_dot_diameter = 0.011;  // m
  double dot_clearance = 0.002;     // m, between two dots' plates seen from above
  // Throws std::invalid_argument naming the field that is wrong.
  void Validate() const;
};

// A target of p features labelled 1..p: the origin, axis and plane features (labels 1, 2,
// 3) in the xy-plane of O, the others at heights in [-min_depth, max_height], all within
// the extent and apart by their plates (1.5 dot diameters, the renderer's plate) plus
// dot_clearance; distinct dot diameters, evenly spaced over [min, max] and shuffled.
// The square widens by 10 % every 100 draws that fail to place them; throws
// std::runtime_error if 1000 draws fail.
TargetConfig RandomTarget(const RandomTargetOptions& options, std::mt19937_64* rng);

// The square region of the plane z_B = plane_height that the camera at X_BC sees: the
// bounding box of the image corners' rays there (x_min, x_max, y_min, y_max in B, m).
// Throws std::domain_error if a corner ray does not reach the plane.
Eigen::Vector4d ViewFootprint(const CameraIntrinsics& intrinsics, const Pose& X_BC,
                              double plane_height);

// The desired X_EO for `target`: the camera looking straight down on the centroid of the
// points with the target's x axis along the image's u axis, R_CO* = Rx(pi), at the smallest
// depth at which every point lies inside the central `fill` share of the image's width and
// height. Throws std::invalid_argument for fill outside (0, 1].
Pose DesiredPoseAbove(const TargetConfig& target, const CameraIntrinsics& intrinsics,
                      const Pose& X_EC, double fill);

}  // namespace pbvs
