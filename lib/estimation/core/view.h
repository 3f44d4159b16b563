#pragma once
// The input of every online estimator (target_estimator.h): one camera frame of tracked
// features with the encoders' end-effector pose at its exposure.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "geometry/pose.h"

namespace pbvs {

// One camera view: pixel positions (2 x p, layout order), which are present, and the
// end-effector pose in the base from the encoders at the exposure time.
struct View {
  int64_t utime = 0;
  Eigen::Matrix2Xd uv_px;
  std::vector<bool> found;
  Pose X_BE = Pose::Identity();
};

}  // namespace pbvs
