#pragma once
// The wrist camera's config (config/camera.yaml): intrinsics, hand-eye calibration X_EC and
// pixel noise. Intrinsics are written inline,
//   intrinsics: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}
// or taken from a ViSP camera XML file (as written by ViSP's calibration tools),
//   intrinsics: {visp_xml: camera_visp.xml, camera_name: pbvs_wrist_camera}
// with an optional `projection: without_distortion` (the only model the pinhole supports).
// The XML path is relative to the YAML file; width and height come from the XML.

#include <string>

#include "camera/pinhole_camera.h"
#include "config/yaml_reader.h"
#include "geometry/pose.h"

namespace pbvs {

struct CameraConfig {
  CameraIntrinsics intrinsics;
  // Camera frame C in the end-effector flange frame E (hand-eye calibration).
  Pose X_EC = Pose::Identity();
  // Standard deviation of the pixel measurement noise on u and v, pixels.
  double pixel_noise_std = 0.5;
};

// Reads intrinsics from a section holding either px, py, u0, v0, width, height (all
// required) or visp_xml, camera_name[, projection]. Throws ConfigError.
CameraIntrinsics LoadCameraIntrinsics(const YamlReader& camera_section);

// Reads a camera file with keys `intrinsics` (a section as above; its visp_xml keys may
// instead sit at the top level), `X_EC` (a pose, see YamlReader::GetPose, required) and
// `pixel_noise_std` (pixels, > 0, default 0.5). Throws ConfigError.
CameraConfig LoadCameraConfig(const std::string& path);
CameraConfig LoadCameraConfig(const YamlReader& reader);

// The config as YAML that LoadCameraConfig reads back (intrinsics inline, rpy in deg), for
// echoing the values in use at start-up.
std::string CameraConfigToYaml(const CameraConfig& config);

}  // namespace pbvs
