#pragma once
// Arm poses for calibration views (pbvs_calibration_poses, docs/hardware.md): the camera on
// cones about a point it looks at, at a few tilts from the vertical and azimuths around it,
// each solved with the 5-DOF arm's look-at inverse kinematics (the roll about the optical
// axis is the arm's). Tilted views are what determine a focal length (Zhang) and spread the
// rotation axes a hand-eye solution needs (Tsai-Lenz).

#include <vector>

#include "geometry/pose.h"
#include "robot/serial_arm.h"

namespace pbvs {

struct ViewPlanOptions {
  double distance = 0.26;                      // m from the camera to the point
  std::vector<double> tilts_deg = {0.0, 15.0, 28.0};  // from the vertical through the point
  int azimuths = 6;                            // per non-zero tilt, evenly around
  // Each reachable view again with the last joint (the flange roll) turned by these: a
  // 5-DOF arm tilts the camera only in its own vertical plane, and turning the roll turns
  // that tilt's axis in the image, which a calibration needs too.
  std::vector<double> rolls_deg = {0.0, -45.0, 45.0};
  // Each rolled view aimed at the point again. The camera sits off the roll axis (45 mm in
  // config/camera.yaml), so the roll alone swings the point up to 140 px off the image's
  // centre at 90 deg and a board larger than about 80 mm out of the image; re-solved from
  // the rolled camera's centre, the look-at IK keeps the roll and brings the board back to
  // the centre, which is what a hand-eye calibration with a large board needs. Off by
  // default: pbvs_calibrate_camera wants the board all over the image.
  bool centre_rolled_views = false;
  // Throws std::invalid_argument naming the field, what was expected and what was received.
  void Validate() const;
};

struct PlannedView {
  JointVector q;
  Vector3 p_BC = Vector3::Zero();  // the camera centre asked for
  double tilt_deg = 0.0;
  double azimuth_deg = 0.0;
  double roll_deg = 0.0;  // added to the last joint
};

// The reachable views, in order (the vertical one first, then each tilt's azimuths), each
// IK seeded with the previous solution (starting at q_seed) so neighbouring views stay on one
// branch. A view the arm reaches only approximately is kept if the camera is within 5 mm of
// the asked-for centre and points within 2 deg of the point; others are left out.
std::vector<PlannedView> PlanCalibrationViews(const SerialArm& arm, const Pose& X_EC,
                                              const Vector3& look_at_B, const JointVector& q_seed,
                                              const ViewPlanOptions& options = {});

}  // namespace pbvs
