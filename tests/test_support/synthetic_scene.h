#pragma once
// A noise-free synthetic scene for the two-view and closed-loop tests: the paper's target on
// the table z_B = 0 of the robot base, the test camera and hand-eye calibration, and views
// from camera poses. X_BE is built as X_BC * X_EC^-1, without a robot.

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "camera/pinhole_camera.h"
#include "estimation/core/model_measurement.h"
#include "geometry/pose.h"
#include "test_support/look_at.h"
#include "test_support/paper_target.h"

namespace pbvs {
namespace test {

class SyntheticScene {
 public:
  SyntheticScene()
      : camera_(TestCamera()),
        X_EC_(TestX_EC()),
        X_BO_(MakePose(Eigen::AngleAxisd(0.4, Vector3::UnitZ()).toRotationMatrix(),
                       Vector3(0.35, 0.05, 0.0))),
        points_O_(PaperPointsO()) {}

  const PinholeCamera& camera() const { return camera_; }
  const Pose& X_EC() const { return X_EC_; }
  const Pose& X_BO() const { return X_BO_; }
  const Eigen::Matrix3Xd& points_O() const { return points_O_; }
  // A point near the middle of the target, for cameras to look at.
  Vector3 target_centre_B() const { return X_BO_ * Vector3(0.03, 0.015, 0.005); }

  // Exact view of the target from a camera at X_BC.
  View ViewFrom(const Pose& X_BC, int64_t utime = 0) const {
    View view;
    view.utime = utime;
    view.X_BE = X_BC * X_EC_.inverse();
    view.uv_px = ProjectPoints(camera_, X_BC.inverse() * X_BO_, points_O_);
    view.found = AllFound(static_cast<int>(points_O_.cols()));
    return view;
  }
  // The true X_EO of a view.
  Pose X_EO(const View& view) const { return view.X_BE.inverse() * X_BO_; }

  // Camera on a circle of `radius` at `height` above the target centre, looking at it.
  Pose OrbitX_BC(double phase, double radius = 0.08, double height = 0.24) const {
    return OrbitCamera(target_centre_B(), radius, height, phase);
  }

 private:
  PinholeCamera camera_;
  Pose X_EC_;
  Pose X_BO_;
  Eigen::Matrix3Xd points_O_;
};

}  // namespace test
}  // namespace pbvs
