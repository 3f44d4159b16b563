// pbvs_frames_to_video: a folder of frames as a lossless video file, checked frame by frame
// after writing (lib/camera_driver/video_export.h). For re-running recorded footage through
// pbvs_camera --source file:VIDEO.

#include <iostream>
#include <string>

#include "camera_driver/video_export.h"
#include "runtime/process.h"

namespace {

constexpr const char* kName = "pbvs_frames_to_video";
constexpr const char* kUsage = R"(usage: pbvs_frames_to_video --frames DIR --out VIDEO [options]

Writes the images of DIR (in name order) to VIDEO with a lossless codec, reads it back and
compares every frame with its original. Exit 1 unless every frame comes back identical.

options:
  --frames DIR     the frames (e.g. pbvs_camera_sim --save-frames DIR)
  --out VIDEO      the file to write (.mkv or .avi)
  --codec FOURCC   the codec (default FFV1, lossless)
  --fps HZ         the frame rate written in the file (default 30)
  --help           this text
)";

int Run(const pbvs::CommandLine& cli, const std::string&) {
  if (!cli.Has("frames") || !cli.Has("out")) {
    throw pbvs::CommandLineError("expected --frames DIR and --out VIDEO");
  }
  const pbvs::VideoExportResult r =
      pbvs::ExportFramesToVideo(cli.Get("frames", ""), cli.Get("out", ""), cli.Get("codec", "FFV1"),
                                cli.GetDouble("fps", 30.0));
  std::cout << kName << ": " << r.frames << " frames written, " << r.read_back << " read back, "
            << r.identical << " identical to their original (largest difference "
            << r.max_abs_difference << " grey levels)" << std::endl;
  return r.read_back == r.frames && r.identical == r.frames ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return pbvs::RunProcess({kName, kUsage, {"frames", "out", "codec", "fps"}, {}}, argc, argv, Run);
}
