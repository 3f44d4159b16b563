#include "viewer/overlay.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "lcm_bridge/bus_names.h"

namespace pbvs {
namespace {

const cv::Scalar kGreen(0, 200, 0), kRed(0, 0, 255), kYellow(0, 220, 255), kMagenta(255, 0, 255),
    kBlue(255, 80, 0), kWhite(255, 255, 255), kBlack(0, 0, 0);

cv::Point Pixel(const Vector2& uv) {
  return {static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y()))};
}

// Projects p_C if it is in front of the camera.
bool ProjectIfVisible(const PinholeCamera& camera, const Vector3& p_C, Vector2* uv) {
  if (!p_C.allFinite() || p_C.z() < 1e-3) return false;
  *uv = camera.Project(p_C);
  return uv->allFinite() && std::abs(uv->x()) < 1e5 && std::abs(uv->y()) < 1e5;
}

// The number of characters of the status font that fit a line of the image.
int CharactersPerLine(int width) { return std::max(20, (width - 16) / 9); }

// `text` split at spaces into lines of at most `width` characters (longer words are cut),
// at most max_lines of them (the last ending in "..." if text is left over).
std::vector<std::string> Wrap(const std::string& text, size_t width, size_t max_lines) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream words(text);
  std::string word;
  while (words >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word.substr(0, width);
  }
  if (!line.empty()) lines.push_back(line);
  if (lines.size() > max_lines) {
    lines.resize(max_lines);
    std::string& last = lines.back();
    last = last.substr(0, width > 3 ? width - 3 : 0) + "...";
  }
  return lines;
}

void StatusLine(cv::Mat* canvas, const std::string& text, int row) {
  // Rows from the top for row >= 0, from the bottom for row < 0 (-1 the last).
  const int y = row >= 0 ? 20 + 20 * row : canvas->rows + 20 * row + 6;
  const cv::Point at(8, y);
  cv::putText(*canvas, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, kBlack, 3, cv::LINE_AA);
  cv::putText(*canvas, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, kWhite, 1, cv::LINE_AA);
}

}  // namespace

ColorImage DrawOverlay(const ViewerInputs& in, const PinholeCamera& camera, const Pose& X_EC) {
  const GrayImage& gray = in.image;
  if (gray.width <= 0 || gray.height <= 0 ||
      gray.pixels.size() != static_cast<size_t>(gray.width) * gray.height) {
    throw std::invalid_argument("viewer: expected an image of width x height pixels, received " +
                                std::to_string(gray.pixels.size()) + " bytes for " +
                                std::to_string(gray.width) + "x" + std::to_string(gray.height));
  }
  const cv::Mat source(gray.height, gray.width, CV_8UC1, const_cast<uint8_t*>(gray.pixels.data()));
  cv::Mat canvas;
  cv::cvtColor(source, canvas, cv::COLOR_GRAY2BGR);

  if (in.prediction) {
    for (const ImageFeature& f : in.prediction->features) {
      if (!f.found || !f.uv.allFinite()) continue;
      const Vector2 half = f.window_half_size;
      cv::rectangle(canvas, Pixel(f.uv - half), Pixel(f.uv + half), kYellow, 1);
    }
  }
  const Pose X_CE = X_EC.inverse();
  if (in.pose && in.model && in.pose->status == PoseEstimateStatus::kTracking) {
    const Pose X_CO = X_CE * in.pose->X_EO;
    for (int j = 0; j < in.model->points_O.cols(); ++j) {
      Vector2 uv;
      if (ProjectIfVisible(camera, X_CO * Vector3(in.model->points_O.col(j)), &uv)) {
        cv::circle(canvas, Pixel(uv), 9, kMagenta, 1, cv::LINE_AA);
      }
    }
    // The target frame's axes, 3 cm long.
    Vector2 origin;
    if (ProjectIfVisible(camera, X_CO.translation(), &origin)) {
      const cv::Scalar colours[3] = {kRed, kGreen, kBlue};
      for (int axis = 0; axis < 3; ++axis) {
        Vector2 tip;
        if (ProjectIfVisible(camera, X_CO * Vector3(0.03 * Vector3::Unit(axis)), &tip)) {
          cv::arrowedLine(canvas, Pixel(origin), Pixel(tip), colours[axis], 2, cv::LINE_AA, 0,
                          0.15);
        }
      }
    }
  }
  if (in.features) {
    for (const ImageFeature& f : in.features->features) {
      if (f.found && f.uv.allFinite()) {
        cv::drawMarker(canvas, Pixel(f.uv), kGreen, cv::MARKER_CROSS, 12, 1, cv::LINE_AA);
        cv::putText(canvas, std::to_string(f.label), Pixel(f.uv + Vector2(7, -7)),
                    cv::FONT_HERSHEY_SIMPLEX, 0.45, kGreen, 1, cv::LINE_AA);
      }
    }
  }

  std::ostringstream line1, line2, line3;
  line1 << std::fixed << std::setprecision(2) << "frame " << gray.seq;
  if (in.pose) {
    line1 << "  pose " << ToString(in.pose->status) << " (" << in.pose->num_features_used
          << " features)  p_EO [" << 1e3 * in.pose->X_EO.translation().x() << ", "
          << 1e3 * in.pose->X_EO.translation().y() << ", " << 1e3 * in.pose->X_EO.translation().z()
          << "] mm";
  }
  if (in.model) {
    const double max_std = in.model->std_O.size() ? in.model->std_O.maxCoeff() : 0.0;
    line2 << std::fixed << std::setprecision(3) << "model v" << in.model->model_version << " "
          << in.model->update_count << " updates, max std " << 1e3 * max_std << " mm"
          << (in.model->converged ? " (converged, " : " (threshold ") << 1e3 * in.model->converged_std
          << " mm)";
  }
  if (in.servo) {
    line3 << std::fixed << std::setprecision(2) << "servo " << ToString(in.servo->mode) << " |t| "
          << 1e3 * in.servo->error_translation_norm << " mm |tu| "
          << in.servo->error_rotation_norm * 180.0 / M_PI << " deg";
    if (in.servo->reason != ServoReason::kNone) line3 << "  waits: " << ToString(in.servo->reason);
  }
  StatusLine(&canvas, line1.str(), 0);
  if (!line2.str().empty()) StatusLine(&canvas, line2.str(), 1);
  if (!line3.str().empty()) StatusLine(&canvas, line3.str(), 2);
  // At the bottom, what the controller says and why the model last skipped an update.
  std::vector<std::string> bottom;
  const size_t width = static_cast<size_t>(CharactersPerLine(canvas.cols));
  if (in.model && !in.model->converged && !in.model->last_skip_reason.empty()) {
    for (const std::string& line : Wrap("model skipped: " + in.model->last_skip_reason, width, 2)) {
      bottom.push_back(line);
    }
  }
  if (in.servo && !in.servo->message.empty()) {
    for (const std::string& line : Wrap(in.servo->message, width, 3)) bottom.push_back(line);
  }
  for (size_t k = 0; k < bottom.size(); ++k) {
    StatusLine(&canvas, bottom[k], -static_cast<int>(bottom.size() - k));
  }

  ColorImage out;
  out.width = canvas.cols;
  out.height = canvas.rows;
  out.bgr.assign(canvas.data, canvas.data + canvas.total() * canvas.elemSize());
  return out;
}

void WritePng(const ColorImage& image, const std::string& path) {
  const cv::Mat mat(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.bgr.data()));
  if (!cv::imwrite(path, mat)) throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace pbvs
