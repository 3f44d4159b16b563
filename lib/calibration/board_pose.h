#pragma once
// The pose of a calibration board in the camera from its detected points (OpenCV solvePnP,
// iterative, with the pinhole intrinsics), and how well that pose reprojects them. Used by
// the hand-eye collector on every sample and by the hand-eye noise study.

#include <optional>
#include <vector>

#include "calibration/calibration_board.h"
#include "camera/pinhole_camera.h"
#include "geometry/pose.h"

namespace pbvs {

struct BoardPose {
  Pose X_CO;                 // the board frame O in the camera frame C
  double rms_px = 0.0;       // reprojection RMS of the points, per coordinate
};

// nullopt if solvePnP fails. points: in board.Points() order, pixels.
std::optional<BoardPose> EstimateBoardPose(const std::vector<Vector2>& points,
                                           const CalibrationBoard& board,
                                           const CameraIntrinsics& intrinsics);

}  // namespace pbvs
