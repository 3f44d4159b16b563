#pragma once
// The calibration target pbvs_calibrate_camera looks for (docs/hardware.md, "Camera
// calibration"): a chessboard's inner corners or a symmetric circle grid's centres, found
// with OpenCV's findChessboardCorners (refined by cornerSubPix) or findCirclesGrid.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/pose.h"

namespace pbvs {

struct CalibrationBoard {
  enum class Kind { kChessboard, kCircleGrid };
  Kind kind = Kind::kChessboard;
  int cols = 9;          // inner corners (circles) along the board's x
  int rows = 6;          // ... along its y
  double spacing = 0.012;  // m between neighbouring corners (circle centres)
  // The points in the board's frame (z = 0), row by row along x: OpenCV's detection order.
  Eigen::Matrix3Xd Points() const;
};

// "chessboard:9x6:0.012" or "circles:7x5:0.02" (cols x rows, spacing in m). Throws
// std::invalid_argument naming what was expected and what was received.
CalibrationBoard ParseBoardSpec(const std::string& text);
std::string Describe(const CalibrationBoard& board);

// The board's points in a GRAY8 image (width * height bytes, row-major), in Points() order,
// or nullopt if the whole board is not found.
std::optional<std::vector<Vector2>> DetectBoard(const std::vector<uint8_t>& pixels, int width,
                                                int height, const CalibrationBoard& board);

}  // namespace pbvs
