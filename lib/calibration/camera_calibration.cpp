#include "calibration/camera_calibration.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpXmlParserCamera.h>

namespace pbvs {
namespace {

constexpr int kCoverageCols = 8, kCoverageRows = 6;

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("camera calibration options: " + what);
}

struct Fit {
  cv::Mat K, distortion;
  std::vector<cv::Mat> rvecs, tvecs;
  double rms = 0.0;
};

Fit RunCalibration(const std::vector<std::vector<cv::Point3f>>& object,
                   const std::vector<std::vector<cv::Point2f>>& image, cv::Size size, int flags) {
  Fit fit;
  fit.rms = cv::calibrateCamera(object, image, size, fit.K, fit.distortion, fit.rvecs, fit.tvecs,
                                flags);
  return fit;
}

// Sum of squared reprojection errors (px^2) of view v under a fit.
double SquaredReprojection(const Fit& fit, size_t v, const std::vector<cv::Point3f>& object,
                           const std::vector<cv::Point2f>& image) {
  std::vector<cv::Point2f> projected;
  cv::projectPoints(object, fit.rvecs[v], fit.tvecs[v], fit.K, fit.distortion, projected);
  double sq = 0.0;
  for (size_t k = 0; k < projected.size(); ++k) {
    const cv::Point2f d = projected[k] - image[k];
    sq += d.x * d.x + d.y * d.y;
  }
  return sq;
}

}  // namespace

void CameraCalibrationOptions::Validate() const {
  Require(min_images >= 3, "min_images: expected >= 3, received " + std::to_string(min_images));
  Require(min_coverage >= 0.0 && min_coverage <= 1.0,
          "min_coverage: expected a share in [0, 1], received " + std::to_string(min_coverage));
  Require(min_tilt_spread_deg >= 0.0 && min_tilt_spread_deg < 90.0,
          "min_tilt_spread_deg: expected [0, 90) deg, received " +
              std::to_string(min_tilt_spread_deg));
  Require(max_rms_px > 0.0, "max_rms_px: expected > 0, received " + std::to_string(max_rms_px));
  Require(max_distortion_px > 0.0,
          "max_distortion_px: expected > 0, received " + std::to_string(max_distortion_px));
}

CameraCalibrationResult CalibrateCamera(const std::vector<BoardView>& views, int width,
                                        int height, const CalibrationBoard& board,
                                        const CameraCalibrationOptions& options) {
  options.Validate();
  const Eigen::Matrix3Xd board_points = board.Points();
  const int n = static_cast<int>(board_points.cols());
  if (static_cast<int>(views.size()) < options.min_images) {
    throw CalibrationRefused("expected at least " + std::to_string(options.min_images) +
                             " views with the whole board found, received " +
                             std::to_string(views.size()) +
                             ": take more images, the board whole in each");
  }
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  std::vector<bool> cells(kCoverageCols * kCoverageRows, false);
  for (const BoardView& view : views) {
    if (static_cast<int>(view.points.size()) != n) {
      throw std::invalid_argument("view " + view.name + ": expected " + std::to_string(n) +
                                  " board points, received " + std::to_string(view.points.size()));
    }
    std::vector<cv::Point3f> o;
    std::vector<cv::Point2f> i;
    for (int k = 0; k < n; ++k) {
      o.emplace_back(static_cast<float>(board_points(0, k)), static_cast<float>(board_points(1, k)), 0.f);
      const Vector2& p = view.points[static_cast<size_t>(k)];
      i.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
      const int cu = std::clamp(static_cast<int>(p.x() * kCoverageCols / width), 0, kCoverageCols - 1);
      const int cv_ = std::clamp(static_cast<int>(p.y() * kCoverageRows / height), 0, kCoverageRows - 1);
      cells[static_cast<size_t>(cv_ * kCoverageCols + cu)] = true;
    }
    object.push_back(std::move(o));
    image.push_back(std::move(i));
  }
  CameraCalibrationResult result;
  result.coverage = static_cast<double>(std::count(cells.begin(), cells.end(), true)) / cells.size();
  if (result.coverage < options.min_coverage) {
    std::ostringstream msg;
    msg << "the views are clustered in the image: the board's points reach "
        << std::setprecision(2) << 100.0 * result.coverage << " % of an 8 x 6 grid over it, "
        << "expected at least " << 100.0 * options.min_coverage
        << " %: move the board (or the camera) so that it is seen near every edge and corner";
    throw CalibrationRefused(msg.str());
  }
  const cv::Size size(width, height);
  // The pinhole this project models, and the same with k1, k2 to see what it ignores.
  const int pinhole_flags = cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2 |
                            cv::CALIB_FIX_K3;
  const Fit pinhole = RunCalibration(object, image, size, pinhole_flags);
  const Fit radial = RunCalibration(object, image, size, cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_K3);
  // Tilts: the boards' normals in the camera, and the widest angle between two of them.
  std::vector<cv::Vec3d> normals;
  double total_sq = 0.0;
  int total_points = 0;
  for (size_t v = 0; v < views.size(); ++v) {
    cv::Mat R;
    cv::Rodrigues(pinhole.rvecs[v], R);
    const cv::Vec3d normal(R.at<double>(0, 2), R.at<double>(1, 2), R.at<double>(2, 2));
    normals.push_back(normal);
    const double sq = SquaredReprojection(pinhole, v, object[v], image[v]);
    total_sq += sq;
    total_points += n;
    CalibratedView out;
    out.name = views[v].name;
    out.rms_px = std::sqrt(sq / (2.0 * n));
    out.tilt_deg = std::acos(std::min(1.0, std::abs(normal[2]))) * 180.0 / M_PI;
    result.views.push_back(out);
  }
  for (size_t a = 0; a < normals.size(); ++a) {
    for (size_t b = a + 1; b < normals.size(); ++b) {
      const double c = std::clamp(std::abs(normals[a].dot(normals[b])), 0.0, 1.0);
      result.tilt_spread_deg = std::max(result.tilt_spread_deg, std::acos(c) * 180.0 / M_PI);
    }
  }
  if (result.tilt_spread_deg < options.min_tilt_spread_deg) {
    std::ostringstream msg;
    msg << std::setprecision(3) << "the views are clustered in orientation: the boards' normals "
        << "are at most " << result.tilt_spread_deg << " deg apart, expected at least "
        << options.min_tilt_spread_deg
        << " deg: tilt the board (or the camera) by 20-45 deg in several directions";
    throw CalibrationRefused(msg.str());
  }
  result.rms_px = std::sqrt(total_sq / (2.0 * total_points));
  result.intrinsics.px = pinhole.K.at<double>(0, 0);
  result.intrinsics.py = pinhole.K.at<double>(1, 1);
  result.intrinsics.u0 = pinhole.K.at<double>(0, 2);
  result.intrinsics.v0 = pinhole.K.at<double>(1, 2);
  result.intrinsics.width = width;
  result.intrinsics.height = height;
  result.k1 = radial.distortion.at<double>(0);
  result.k2 = radial.distortion.at<double>(1);
  {
    // Per coordinate, as rms_px (calibrateCamera's own figure is per point, sqrt(2) larger).
    double sq = 0.0;
    for (size_t v = 0; v < views.size(); ++v) sq += SquaredReprojection(radial, v, object[v], image[v]);
    result.rms_with_distortion_px = std::sqrt(sq / (2.0 * total_points));
  }
  {
    // The image's farthest corner from the principal point, in normalised coordinates.
    const double fx = radial.K.at<double>(0, 0), fy = radial.K.at<double>(1, 1);
    const double cx = radial.K.at<double>(0, 2), cy = radial.K.at<double>(1, 2);
    const double x = std::max(cx, width - cx) / fx, y = std::max(cy, height - cy) / fy;
    const double r2 = x * x + y * y;
    const double scale = result.k1 * r2 + result.k2 * r2 * r2;
    result.distortion_at_corner_px = std::hypot(scale * x * fx, scale * y * fy);
  }
  if (result.rms_px > options.max_rms_px) {
    std::ostringstream msg;
    msg << std::setprecision(3) << "reprojection RMS " << result.rms_px << " px above "
        << options.max_rms_px << " px";
    result.failures.push_back(msg.str());
  }
  if (result.distortion_at_corner_px > options.max_distortion_px) {
    std::ostringstream msg;
    msg << std::setprecision(3) << "the lens distorts the image's corners by "
        << result.distortion_at_corner_px << " px (k1 " << result.k1 << ", k2 " << result.k2
        << "), above " << options.max_distortion_px
        << " px, and this project's pinhole model ignores it: undistort the images first";
    result.failures.push_back(msg.str());
  }
  result.pass = result.failures.empty();
  return result;
}

std::string CalibrationReport(const CameraCalibrationResult& r, const CalibrationBoard& board) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3);
  out << "board: " << Describe(board) << "\n"
      << "views: " << r.views.size() << "; coverage " << 100.0 * r.coverage
      << " % of an 8 x 6 grid; tilt spread " << r.tilt_spread_deg << " deg\n"
      << "pinhole: px " << r.intrinsics.px << ", py " << r.intrinsics.py << ", u0 "
      << r.intrinsics.u0 << ", v0 " << r.intrinsics.v0 << " (" << r.intrinsics.width << "x"
      << r.intrinsics.height << "); reprojection RMS " << r.rms_px << " px\n"
      << "with radial distortion: k1 " << r.k1 << ", k2 " << r.k2 << ", RMS "
      << r.rms_with_distortion_px << " px; it moves the image's corner by "
      << r.distortion_at_corner_px << " px\n"
      << "| view | RMS (px) | tilt (deg) |\n|---|---|---|\n";
  for (const CalibratedView& v : r.views) {
    out << "| " << v.name << " | " << v.rms_px << " | " << v.tilt_deg << " |\n";
  }
  out << "verdict: " << (r.pass ? "PASS" : "FAIL");
  for (const std::string& why : r.failures) out << "; " << why;
  out << "\n";
  return out.str();
}

void WriteVispCameraXml(const CameraIntrinsics& k, const std::string& camera_name,
                        const std::string& path) {
  vpCameraParameters camera;
  camera.initPersProjWithoutDistortion(k.px, k.py, k.u0, k.v0);
  vpXmlParserCamera parser;
  if (parser.save(camera, path, camera_name, static_cast<unsigned>(k.width),
                  static_cast<unsigned>(k.height)) != vpXmlParserCamera::SEQUENCE_OK) {
    throw std::runtime_error("cannot write the ViSP camera XML '" + path + "' (camera '" +
                             camera_name + "': an existing file may already hold that name)");
  }
}

}  // namespace pbvs
