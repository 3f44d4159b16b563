#pragma once
// Random scenes for the estimator study (the `scene_distribution:` block of a dekf
// scenario): the same estimators run on scenes the configs were not written for. Each scene
// is drawn from a seed: a target of p features (random non-coplanar shape, random frame
// features, so the frame O is tilted against the table), its placement and yaw, a camera
// (intrinsics and X_EC), a line of sight, a motion of one of three families, the
// ROBOT_STATUS rate and phase the encoders are read at (exposures fall off that grid and
// the reading is interpolated to them, as the estimator node does) and the encoder step.
//
// Every motion is sized by the parallax it gives at the target (the angle there between
// opposite views), then shrunk until every feature stays inside the image and every joint
// inside its limits over the whole run; a scene that cannot be is drawn again. Where a
// 5-joint arm cannot look at the target exactly, the IK's least-squares compromise is the
// motion (the true camera pose is its forward kinematics either way).

#include <cstdint>
#include <string>
#include <vector>

#include "experiment/scenario.h"
#include "experiment/scene_distribution_options.h"

namespace pbvs {

struct DrawnScene {
  // The base with the drawn target, X_BO, camera (intrinsics, X_EC) and encoder step.
  Scenario scenario;
  uint64_t seed = 0;
  SceneMotionFamily family = SceneMotionFamily::kEllipse;
  double parallax_deg = 0.0;     // drawn
  double motion_scale = 1.0;     // the share of it kept (every feature in view)
  std::string shrink_reason;     // why the larger shares were refused ("" if not shrunk)
  double period = 0.0;           // s
  double status_rate_hz = 0.0;
  double fov_deg = 0.0;
  double depth = 0.0;            // m, camera to target centroid at the centre of the motion
  double extent = 0.0;           // m
  std::vector<JointVector> q_true;     // at each frame (t = i / camera_rate)
  std::vector<JointVector> q_encoder;  // the quantised ROBOT_STATUS readings around each
                                       // exposure, interpolated linearly to it
  std::string Describe() const;        // one line
};

// Throws std::invalid_argument for bad options, std::runtime_error if 50 draws from this
// seed give no feasible scene (naming why the last one failed).
DrawnScene DrawScene(const Scenario& base, const SceneDistributionOptions& options,
                     uint64_t seed);

}  // namespace pbvs
