#include "calibration/view_planner.h"

#include <cmath>

#include <gtest/gtest.h>

#include "config/camera_config.h"
#include "config/robot_config.h"
#include "test_support/config_test_support.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

constexpr double kDeg = M_PI / 180.0;
const Vector3 kLookAt(0.35, -0.07, 0.015);

// The angle between the optical axis and the direction to the point (deg).
double AimError(const SerialArm& arm, const Pose& X_EC, const JointVector& q) {
  const Pose X_BC = arm.ForwardKinematics(q) * X_EC;
  const Vector3 to_point = (kLookAt - X_BC.translation()).normalized();
  return std::acos(std::min(1.0, X_BC.linear().col(2).dot(to_point))) / kDeg;
}

// The camera sits 45 mm off the roll axis: a roll alone swings the optical axis off the
// point; centre_rolled_views aims every rolled view at it again and keeps its roll.
TEST(ViewPlannerTest, CentredRollsAimAtThePointAndKeepTheirRoll) {
  const RobotConfig robot = LoadRobotConfig(test::SourceConfigDir() + "/robot.yaml");
  const CameraConfig camera = LoadCameraConfig(test::SourceConfigDir() + "/camera.yaml");
  const SerialArm arm(robot.arm);
  ViewPlanOptions options;
  options.tilts_deg = {0.0, 15.0, 28.0};
  options.rolls_deg = {0.0, -90.0, 90.0};
  const std::vector<PlannedView> plain = PlanCalibrationViews(arm, camera.X_EC, kLookAt, robot.home_position, options);
  double worst_plain = 0.0;
  for (const PlannedView& view : plain) worst_plain = std::max(worst_plain, AimError(arm, camera.X_EC, view.q));
  EXPECT_GT(worst_plain, 8.0);
  options.centre_rolled_views = true;
  const std::vector<PlannedView> centred = PlanCalibrationViews(arm, camera.X_EC, kLookAt, robot.home_position, options);
  int rolled = 0;
  for (const PlannedView& view : centred) {
    EXPECT_LT(AimError(arm, camera.X_EC, view.q), 2.0) << view.tilt_deg << " " << view.roll_deg;
    EXPECT_TRUE(arm.WithinLimits(view.q));
    if (view.roll_deg == 0.0) continue;
    ++rolled;
    // The roll joint against the unrolled view's of the same tilt and azimuth.
    for (const PlannedView& base : centred) {
      if (base.roll_deg == 0.0 && base.tilt_deg == view.tilt_deg && base.azimuth_deg == view.azimuth_deg) {
        const int last = static_cast<int>(view.q.size()) - 1;
        EXPECT_NEAR((view.q[last] - base.q[last]) / kDeg, view.roll_deg, 10.0);
      }
    }
  }
  EXPECT_GE(rolled, 4);
}

TEST(ViewPlannerTest, InvalidOptionsNameTheField) {
  ViewPlanOptions options;
  options.distance = -1.0;
  test::ExpectThrowWithMessage<std::invalid_argument>([&] { options.Validate(); },
                                                      {"distance: expected a finite distance > 0 m"});
  options = {};
  options.tilts_deg = {85.0};
  test::ExpectThrowWithMessage<std::invalid_argument>([&] { options.Validate(); }, {"tilts_deg", "85"});
}

}  // namespace
}  // namespace pbvs
