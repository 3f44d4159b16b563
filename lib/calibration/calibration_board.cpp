#include "calibration/calibration_board.h"

#include <sstream>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace pbvs {

Eigen::Matrix3Xd CalibrationBoard::Points() const {
  Eigen::Matrix3Xd points(3, cols * rows);
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) points.col(j * cols + i) = Vector3(i * spacing, j * spacing, 0.0);
  }
  return points;
}

CalibrationBoard ParseBoardSpec(const std::string& text) {
  const std::string expected =
      "expected KIND:COLSxROWS:SPACING with KIND chessboard or circles, at least 3x3, spacing "
      "in m (e.g. chessboard:9x6:0.012)";
  CalibrationBoard board;
  const std::size_t a = text.find(':');
  const std::size_t b = a == std::string::npos ? a : text.find(':', a + 1);
  const std::size_t x = a == std::string::npos ? a : text.find('x', a + 1);
  if (b == std::string::npos || x == std::string::npos || x > b) {
    throw std::invalid_argument("--board: " + expected + ", received '" + text + "'");
  }
  const std::string kind = text.substr(0, a);
  if (kind == "chessboard") {
    board.kind = CalibrationBoard::Kind::kChessboard;
  } else if (kind == "circles") {
    board.kind = CalibrationBoard::Kind::kCircleGrid;
  } else {
    throw std::invalid_argument("--board: " + expected + ", received the kind '" + kind + "'");
  }
  try {
    std::size_t used = 0;
    const std::string cols = text.substr(a + 1, x - a - 1), rows = text.substr(x + 1, b - x - 1);
    const std::string spacing = text.substr(b + 1);
    board.cols = std::stoi(cols, &used);
    if (used != cols.size()) throw std::invalid_argument("cols");
    board.rows = std::stoi(rows, &used);
    if (used != rows.size()) throw std::invalid_argument("rows");
    board.spacing = std::stod(spacing, &used);
    if (used != spacing.size()) throw std::invalid_argument("spacing");
  } catch (const std::exception&) {
    throw std::invalid_argument("--board: " + expected + ", received '" + text + "'");
  }
  if (board.cols < 3 || board.rows < 3 || !(board.spacing > 0.0)) {
    throw std::invalid_argument("--board: " + expected + ", received '" + text + "'");
  }
  return board;
}

std::string Describe(const CalibrationBoard& board) {
  std::ostringstream out;
  out << (board.kind == CalibrationBoard::Kind::kChessboard ? "chessboard of " : "circle grid of ")
      << board.cols << " x " << board.rows
      << (board.kind == CalibrationBoard::Kind::kChessboard ? " inner corners " : " circles ")
      << board.spacing << " m apart";
  return out.str();
}

std::optional<std::vector<Vector2>> DetectBoard(const std::vector<uint8_t>& pixels, int width,
                                                int height, const CalibrationBoard& board) {
  if (width <= 0 || height <= 0 ||
      pixels.size() != static_cast<size_t>(width) * static_cast<size_t>(height)) {
    throw std::invalid_argument("DetectBoard: expected width * height GRAY8 bytes, received " +
                                std::to_string(pixels.size()) + " for " + std::to_string(width) +
                                "x" + std::to_string(height));
  }
  const cv::Mat image(height, width, CV_8UC1, const_cast<uint8_t*>(pixels.data()));
  const cv::Size size(board.cols, board.rows);
  std::vector<cv::Point2f> found;
  bool ok = false;
  if (board.kind == CalibrationBoard::Kind::kChessboard) {
    // FAST_CHECK rejects an image without a board in milliseconds instead of seconds.
    ok = cv::findChessboardCorners(image, size, found,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE |
                                       cv::CALIB_CB_FAST_CHECK);
    if (ok) {
      cv::cornerSubPix(image, found, cv::Size(5, 5), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3));
    }
  } else {
    ok = cv::findCirclesGrid(image, size, found, cv::CALIB_CB_SYMMETRIC_GRID);
  }
  if (!ok || static_cast<int>(found.size()) != board.cols * board.rows) return std::nullopt;
  std::vector<Vector2> points;
  points.reserve(found.size());
  for (const cv::Point2f& p : found) points.emplace_back(p.x, p.y);
  return points;
}

}  // namespace pbvs
