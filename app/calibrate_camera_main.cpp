// pbvs_calibrate_camera: camera intrinsics from images of a calibration board, written as the
// ViSP camera XML camera.yaml reads. All behaviour is in lib/calibration/; this file reads
// the images and writes the results.

#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "calibration/calibration_board.h"
#include "calibration/camera_calibration.h"
#include "camera_driver/frame_source.h"
#include "runtime/process.h"

namespace {

constexpr const char* kName = "pbvs_calibrate_camera";
constexpr int kExitFailedVerdict = 3;

constexpr const char* kUsage = R"(usage: pbvs_calibrate_camera --images DIR --board SPEC --out FILE [options]

Calibrates the camera's pinhole intrinsics (px, py, u0, v0) from the images of a folder
(png, pgm, jpg, ... in name order; e.g. pbvs_camera_sim --mode chessboard --save-frames
DIR, or frames saved from the real camera) showing a calibration board, with OpenCV's
calibrateCamera, and writes them as a ViSP camera XML (camera.yaml: intrinsics:
{visp_xml: FILE, camera_name: NAME}). Prints each image's reprojection RMS and tilt, the
image coverage, the spread of the board's orientations, the radial distortion the pinhole
model ignores, and a verdict.

Refuses (exit 1) fewer than --min-images usable views, views clustered in the image (the
board must reach near every edge) or in orientation (tilt it 20-45 deg several ways).
Writes the XML only on a PASS verdict (exit 0), or with --force; FAIL exits 3.

options:
  --images DIR         the images (required)
  --board SPEC         chessboard:COLSxROWS:SPACING (inner corners) or circles:COLSxROWS:SPACING,
                       spacing in m (required), e.g. chessboard:9x6:0.012
  --out FILE           the ViSP camera XML to write (required)
  --camera-name NAME   the camera's name in it (default: camera)
  --report FILE        also write the report there (Markdown)
  --min-images N       default 10
  --max-rms PX         the verdict's reprojection RMS bound, default 0.5
  --force              write the XML whatever the verdict
  --help               this text
)";

int Run(const pbvs::CommandLine& cli, const std::string&) {
  for (const char* flag : {"images", "board", "out"}) {
    if (!cli.Has(flag)) {
      throw pbvs::CommandLineError(std::string("--") + flag + ": required, received none");
    }
  }
  pbvs::CalibrationBoard board;
  try {
    board = pbvs::ParseBoardSpec(cli.Get("board", ""));
  } catch (const std::invalid_argument& e) {
    throw pbvs::CommandLineError(e.what());
  }
  pbvs::CameraCalibrationOptions options;
  options.min_images = cli.GetInt("min-images", options.min_images, 3);
  options.max_rms_px = cli.GetDouble("max-rms", options.max_rms_px);
  options.Validate();
  const std::vector<std::string> files = pbvs::ImageFilesIn(cli.Get("images", ""));
  std::vector<pbvs::BoardView> views;
  int width = 0, height = 0;
  for (const std::string& file : files) {
    const cv::Mat image = cv::imread(file, cv::IMREAD_GRAYSCALE);
    const std::string name = std::filesystem::path(file).filename().string();
    if (image.empty()) {
      std::cerr << kName << ": " << name << ": not readable, skipped\n";
      continue;
    }
    if (width == 0) {
      width = image.cols;
      height = image.rows;
    } else if (image.cols != width || image.rows != height) {
      throw std::runtime_error(name + ": expected " + std::to_string(width) + "x" +
                               std::to_string(height) + " like the first image, received " +
                               std::to_string(image.cols) + "x" + std::to_string(image.rows));
    }
    const std::vector<uint8_t> pixels(image.datastart, image.dataend);
    const auto points = pbvs::DetectBoard(pixels, width, height, board);
    std::cerr << kName << ": " << name << ": " << (points ? "board found" : "board not found")
              << "\n";
    if (points) views.push_back({name, *points});
  }
  std::cerr << kName << ": " << views.size() << " of " << files.size()
            << " images show the whole board (" << pbvs::Describe(board) << ")" << std::endl;
  const pbvs::CameraCalibrationResult result =
      pbvs::CalibrateCamera(views, width, height, board, options);
  const std::string report = pbvs::CalibrationReport(result, board);
  std::cout << report;
  if (cli.Has("report")) std::ofstream(cli.Get("report", "")) << report;
  const std::string out = cli.Get("out", "");
  if (result.pass || cli.Has("force")) {
    pbvs::WriteVispCameraXml(result.intrinsics, cli.Get("camera-name", "camera"), out);
    std::cerr << kName << ": wrote " << out << (result.pass ? "" : " (--force, verdict FAIL)")
              << std::endl;
  } else {
    std::cerr << kName << ": verdict FAIL: " << out << " not written (--force writes it)"
              << std::endl;
  }
  return result.pass ? 0 : kExitFailedVerdict;
}

}  // namespace

int main(int argc, char** argv) {
  return pbvs::RunProcess(
      {kName, kUsage, {"images", "board", "out", "camera-name", "report", "min-images", "max-rms"}, {"force"}}, argc, argv, Run);
}
