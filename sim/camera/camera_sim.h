#pragma once
// The simulated wrist camera, one frame at a time: from the true joint angles at the
// exposure time, the camera pose X_BC = X_BE(q) X_EC, the rendered image with the sensor's
// blur, noise and quantisation, and the ground truth behind it (SIM_TRUTH).

#include <cstdint>

#include "sim/camera/camera_sim_config.h"
#include "sim/camera/offscreen_renderer.h"
#include "sim/camera/sensor_model.h"
#include "camera/pinhole_camera.h"
#include "lcm_bridge/bus_types.h"
#include "robot/serial_arm.h"

namespace pbvs {

struct CameraFrame {
  GrayImage image;  // CAMERA_IMAGE
  SimTruth truth;   // SIM_TRUTH
};

// The truth of one view: X_EO = X_BE^-1 X_BO, X_BC = X_BE X_EC, the model points and their
// pinhole projections (docs/DESIGN.md: u = u0 + px X/Z, v = v0 + py Y/Z); a feature is visible if
// it is in front of the camera and its centre inside the image (occlusion is not checked).
// uv is 0 for a feature behind the camera.
SimTruth ComputeViewTruth(const PinholeCamera& camera, const Pose& X_BE, const Pose& X_EC,
                          const Pose& X_BO, const TargetConfig& target);

class CameraSim {
 public:
  // Builds the scene and the OSMesa renderer. Throws std::invalid_argument for a scene that
  // cannot be rendered, std::runtime_error if OSMesa fails.
  explicit CameraSim(const CameraSimConfig& config);

  // The frame exposed at exposure_utime (us) with the arm at q (rad), numbered seq. Throws
  // std::invalid_argument if q has the wrong size or is not finite.
  CameraFrame Capture(const JointVector& q, int64_t exposure_utime, int64_t seq);

  const CameraSimConfig& config() const { return config_; }
  const SerialArm& arm() const { return arm_; }
  const OffscreenRenderer& renderer() const { return renderer_; }

 private:
  CameraSimConfig config_;
  SerialArm arm_;
  PinholeCamera camera_;
  OffscreenRenderer renderer_;
  SensorModel sensor_;
};

}  // namespace pbvs
