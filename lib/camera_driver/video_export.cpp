#include "camera_driver/video_export.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "camera_driver/frame_source.h"

namespace pbvs {
namespace {

cv::Mat ReadGrey(const std::string& file) {
  cv::Mat image = cv::imread(file, cv::IMREAD_GRAYSCALE);
  if (image.empty()) throw std::runtime_error("cannot read the image '" + file + "'");
  return image;
}

}  // namespace

VideoExportResult ExportFramesToVideo(const std::string& folder, const std::string& path,
                                      const std::string& fourcc, double fps) {
  if (fourcc.size() != 4) {
    throw std::runtime_error("codec: expected a four-character code such as FFV1, received '" +
                             fourcc + "'");
  }
  const std::vector<std::string> files = ImageFilesIn(folder);
  if (files.empty()) throw std::runtime_error("no images in the folder '" + folder + "'");
  const cv::Mat first = ReadGrey(files.front());
  cv::VideoWriter writer(path, cv::CAP_FFMPEG,
                         cv::VideoWriter::fourcc(fourcc[0], fourcc[1], fourcc[2], fourcc[3]), fps,
                         first.size(), /*isColor=*/false);
  if (!writer.isOpened()) {
    throw std::runtime_error("cannot write '" + path + "' with codec " + fourcc +
                             " through OpenCV's FFmpeg backend (is the codec built in?)");
  }
  VideoExportResult result;
  for (const std::string& file : files) {
    const cv::Mat image = ReadGrey(file);
    if (image.size() != first.size()) {
      throw std::runtime_error("'" + file + "' is " + std::to_string(image.cols) + "x" +
                               std::to_string(image.rows) + ", expected the first image's " +
                               std::to_string(first.cols) + "x" + std::to_string(first.rows));
    }
    writer.write(image);
    ++result.frames;
  }
  writer.release();

  cv::VideoCapture reader(path, cv::CAP_FFMPEG);
  if (!reader.isOpened()) throw std::runtime_error("cannot read back '" + path + "'");
  cv::Mat frame, grey;
  for (const std::string& file : files) {
    if (!reader.read(frame) || frame.empty()) break;
    if (frame.channels() == 3) {
      cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    } else {
      grey = frame;
    }
    ++result.read_back;
    cv::Mat difference;
    cv::absdiff(grey, ReadGrey(file), difference);
    double max_value = 0.0;
    cv::minMaxLoc(difference, nullptr, &max_value);
    result.max_abs_difference = std::max(result.max_abs_difference, static_cast<int>(max_value));
    if (max_value == 0.0) ++result.identical;
  }
  return result;
}

}  // namespace pbvs
