#pragma once
// The camera and the tracker of the in-process closed loop (closed_loop_sim.h), without
// rendering: the true feature points projected through the true camera pose plus Gaussian
// pixel noise. A feature counts as found only where the dot tracker could find it in a
// rendered image: its whole dot (radius f r / depth) in front of the camera and inside the
// image by border_px, and no other dot's disc within min_gap_px of its own (overlapping
// blobs merge). Labels are never swapped; the real processes test the tracker itself.

#include <cstdint>
#include <random>
#include <vector>

#include "camera/pinhole_camera.h"
#include "config/target_config.h"
#include "geometry/pose.h"
#include "lcm_bridge/bus_types.h"

namespace pbvs {

struct FeatureCameraOptions {
  double pixel_noise_std = 0.5;  // px, per coordinate, >= 0
  double border_px = 1.0;        // px, a dot's disc this far inside the image, >= 0
  double min_gap_px = 1.0;       // px, between two dots' discs, >= 0
  // Throws std::invalid_argument naming the field that is wrong.
  void Validate() const;
};

// What one exposure shows, before noise: for the metrics of a run.
struct FeatureVisibility {
  Eigen::Matrix2Xd uv_true;     // px, layout order (NaN behind the camera)
  Eigen::VectorXd radius_px;    // px, projected dot radius (0 behind the camera)
  std::vector<bool> found;      // the rule above
};

class FeatureCamera {
 public:
  // `target` holds the true points (points_O) and dot diameters; X_BO the true target pose.
  // Throws std::invalid_argument for invalid options or a target without dot diameters.
  FeatureCamera(const CameraIntrinsics& intrinsics, const Pose& X_EC, const TargetConfig& target,
                const Pose& X_BO, const FeatureCameraOptions& options, uint64_t seed);

  // The true projections at the flange pose X_BE.
  FeatureVisibility See(const Pose& X_BE) const;
  // IMAGE_FEATURES of an exposure at utime with the true flange pose X_BE: every label of
  // the target, found ones with noisy positions, the others at (0, 0) with found = false.
  FeatureFrame Capture(int64_t utime, int64_t image_seq, const Pose& X_BE);

 private:
  PinholeCamera camera_;
  Pose X_EC_;
  TargetConfig target_;
  Pose X_BO_;
  FeatureCameraOptions options_;
  std::mt19937_64 rng_;
};

}  // namespace pbvs
