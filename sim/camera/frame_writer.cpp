#include "sim/camera/frame_writer.h"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <visp3/core/vpImage.h>
#include <visp3/io/vpImageIo.h>

namespace pbvs {

FrameWriter::FrameWriter(const std::string& directory) : directory_(directory) {
  std::error_code error;
  std::filesystem::create_directories(directory_, error);
  if (error || !std::filesystem::is_directory(directory_)) {
    throw std::runtime_error("--save-frames: cannot create directory '" + directory_ +
                             "': " + error.message());
  }
}

std::string FrameWriter::Write(const GrayImage& image) {
  char name[64];
  std::snprintf(name, sizeof(name), "frame_%06lld.png", static_cast<long long>(image.seq));
  const std::string path = (std::filesystem::path(directory_) / name).string();
  WriteGrayPng(image, path);
  return path;
}

void WriteGrayPng(const GrayImage& image, const std::string& path) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<size_t>(image.width) * image.height) {
    throw std::runtime_error("WriteGrayPng: expected width * height pixels, received " +
                             std::to_string(image.width) + " x " +
                             std::to_string(image.height) + " with " +
                             std::to_string(image.pixels.size()));
  }
  vpImage<unsigned char> frame(static_cast<unsigned int>(image.height),
                               static_cast<unsigned int>(image.width));
  std::copy(image.pixels.begin(), image.pixels.end(), frame.bitmap);
  try {
    vpImageIo::write(frame, path);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write '" + path + "': " + e.what());
  }
}

}  // namespace pbvs
