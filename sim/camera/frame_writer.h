#pragma once
// --save-frames: writes each published image as DIR/frame_<seq>.png (via ViSP's image I/O),
// for inspecting what the tracker was given.

#include <string>

#include "lcm_bridge/bus_types.h"

namespace pbvs {

class FrameWriter {
 public:
  // Creates the directory if needed. Throws std::runtime_error if it cannot.
  explicit FrameWriter(const std::string& directory);
  // Returns the path written. Throws std::runtime_error if the file cannot be written.
  std::string Write(const GrayImage& image);
  const std::string& directory() const { return directory_; }

 private:
  std::string directory_;
};

// Writes one 8-bit grey PNG. Throws std::runtime_error on failure.
void WriteGrayPng(const GrayImage& image, const std::string& path);

}  // namespace pbvs
