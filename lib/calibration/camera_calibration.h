#pragma once
// Camera intrinsics from views of a calibration board (pbvs_calibrate_camera, docs/
// hardware.md "Camera calibration"): OpenCV's calibrateCamera (Zhang's method with
// Levenberg-Marquardt), once with radial distortion (k1, k2) to measure the lens, once as
// the pure pinhole this project models (PinholeCamera: px, py, u0, v0), whose parameters are
// the result. Refuses views that cannot determine them (too few, clustered in the image or
// in orientation) and judges the result: its reprojection RMS, and how far the distortion
// it ignores moves the image's corners.

#include <stdexcept>
#include <string>
#include <vector>

#include "calibration/calibration_board.h"
#include "camera/pinhole_camera.h"

namespace pbvs {

struct CameraCalibrationOptions {
  int min_images = 10;             // views with the whole board found
  // Share of the cells of an 8 x 6 grid over the image that hold a detected point in at
  // least one view: the image's edges must be seen for u0, v0 and the distortion.
  double min_coverage = 0.5;
  // Largest angle between two views' board normals (deg): the focal length is determined
  // only by foreshortening, which fronto-parallel views lack (Zhang 2000).
  double min_tilt_spread_deg = 20.0;
  double max_rms_px = 0.5;         // the pinhole fit's reprojection RMS, for the verdict
  // The radial distortion the pinhole ignores, at the image's corners (px), for the verdict.
  double max_distortion_px = 1.0;
  void Validate() const;
};

struct BoardView {
  std::string name;              // the image file, for the report
  std::vector<Vector2> points;   // the board's points in it, CalibrationBoard::Points order
};

struct CalibratedView {
  std::string name;
  double rms_px = 0.0;     // the pinhole fit's reprojection RMS in this view
  double tilt_deg = 0.0;   // angle of the board's normal to the optical axis
};

struct CameraCalibrationResult {
  CameraIntrinsics intrinsics;    // the pinhole fit (no distortion): what is written
  double rms_px = 0.0;            // its reprojection RMS over every point of every view
  double k1 = 0.0, k2 = 0.0;      // the radial distortion of the second fit (OpenCV's model)
  double rms_with_distortion_px = 0.0;
  double distortion_at_corner_px = 0.0;  // how far k1, k2 move the image's corner
  std::vector<CalibratedView> views;
  double coverage = 0.0;          // share of the 8 x 6 cells seen
  double tilt_spread_deg = 0.0;
  bool pass = false;
  std::vector<std::string> failures;  // why not, for the verdict
};

// Views that cannot determine the intrinsics.
class CalibrationRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws CalibrationRefused naming what is missing (fewer than min_images views, coverage or
// tilt spread below their minimum) and std::invalid_argument for views whose point count is
// not the board's.
CameraCalibrationResult CalibrateCamera(const std::vector<BoardView>& views, int width,
                                        int height, const CalibrationBoard& board,
                                        const CameraCalibrationOptions& options);

// The report: the intrinsics, each view's RMS and tilt, coverage, spread and the verdict.
std::string CalibrationReport(const CameraCalibrationResult& result, const CalibrationBoard& board);

// Writes the pinhole intrinsics as a ViSP camera XML (vpXmlParserCamera, projection
// perspectiveProjWithoutDistortion), which camera.yaml reads with
// intrinsics: {visp_xml: FILE, camera_name: NAME}. Throws std::runtime_error on failure.
void WriteVispCameraXml(const CameraIntrinsics& intrinsics, const std::string& camera_name,
                        const std::string& path);

}  // namespace pbvs
