#pragma once
// The viewer's picture: the camera image with the tracked features, the predicted search
// windows, the estimated model reprojected through the estimated pose, the target frame's
// axes and a status line. Pure drawing (OpenCV stays in the .cpp), so it is testable and
// the same with or without a display.

#include <cstdint>
#include <optional>
#include <vector>

#include "camera/pinhole_camera.h"
#include "lcm_bridge/bus_types.h"

namespace pbvs {

struct ViewerInputs {
  GrayImage image;
  std::optional<FeatureFrame> features;    // IMAGE_FEATURES of this image, if any
  std::optional<FeatureFrame> prediction;  // the latest FEATURE_PREDICTION
  std::optional<PoseEstimate> pose;        // the latest TARGET_POSE
  std::optional<ModelEstimate> model;      // the latest TARGET_MODEL
  std::optional<ServoStatus> servo;        // the latest PBVS_STATUS
};

struct ColorImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> bgr;  // row-major, 3 bytes per pixel
};

// Colours: tracked features green (red cross if not found), predicted windows yellow, the
// reprojected model magenta circles, the target axes x red / y green / z blue.
ColorImage DrawOverlay(const ViewerInputs& inputs, const PinholeCamera& camera, const Pose& X_EC);

// Writes a PNG; throws std::runtime_error if it cannot.
void WritePng(const ColorImage& image, const std::string& path);

}  // namespace pbvs
