#pragma once
// Recorded footage as a video file: a folder of frames (pbvs_camera_sim --save-frames, or a
// real camera's) written with a lossless codec through OpenCV's FFmpeg backend, then read
// back frame by frame and compared with the originals, so "lossless" is measured, not
// assumed. pbvs_camera plays the file (--source file:VIDEO) as it plays the folder.

#include <string>

namespace pbvs {

struct VideoExportResult {
  int frames = 0;          // written
  int read_back = 0;       // read back from the file
  int identical = 0;       // read back bit for bit equal to their original
  int max_abs_difference = 0;  // grey levels, over every pixel of every frame read back
};

// Writes the images of `folder` (in name order, all of one size, read as 8-bit grey) to
// `path` with the four-character codec `fourcc` (FFV1: lossless) at `fps`. Throws
// std::runtime_error naming the folder, file or codec when one cannot be used.
VideoExportResult ExportFramesToVideo(const std::string& folder, const std::string& path,
                                      const std::string& fourcc = "FFV1", double fps = 30.0);

}  // namespace pbvs
