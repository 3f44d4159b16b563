// pbvs_viewer: shows CAMERA_IMAGE with the tracked features (IMAGE_FEATURES), the predicted
// windows (FEATURE_PREDICTION), the estimated model reprojected through TARGET_POSE, the
// target frame's axes and a status line (TARGET_MODEL, PBVS_STATUS) in a ViSP X11 window;
// --snapshot DIR --every N writes the annotated frames as PNGs, with or without a display.

#include <visp3/core/vpImage.h>
#include <visp3/core/vpRGBa.h>
#include <visp3/gui/vpDisplayX.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <memory>

#include "config/camera_config.h"
#include "lcm_bridge/feature_translators.h"
#include "lcm_bridge/image_translators.h"
#include "lcm_bridge/servo_translators.h"
#include "lcm_bridge/target_translators.h"
#include "pbvs/image_features_t.hpp"
#include "pbvs/image_t.hpp"
#include "pbvs/servo_status_t.hpp"
#include "pbvs/target_model_t.hpp"
#include "pbvs/target_pose_t.hpp"
#include "runtime/process.h"
#include "viewer/overlay.h"

namespace {

constexpr const char* kUsage =
    R"(usage: pbvs_viewer [--config FILE] [--lcm-url URL] [--snapshot DIR [--every N]] [--no-display]

Shows the camera image with the tracked features, predicted windows, reprojected model,
target axes and status in an X11 window (needs $DISPLAY). --snapshot DIR writes every N-th
annotated frame (default 1) as DIR/frame_<seq>.png; --no-display (or no $DISPLAY) with
--snapshot runs headless. Receiving 300 kB images needs a large socket buffer: use an LCM
URL with recv_buf_size (see README) and net.core.rmem_max raised.
)";

constexpr int64_t kFeatureWaitUtime = 30000;

struct Latest {
  pbvs::ViewerInputs inputs;
  std::map<int64_t, pbvs::FeatureFrame> features_by_utime;  // features can arrive after images
  std::map<int64_t, pbvs::PoseEstimate> poses_by_utime;     // and poses after features
  bool have_image = false;
  int64_t rejected = 0;
};

template <typename Message, typename Value>
void Keep(const Message* message, std::optional<Value>* out, Latest* latest) {
  try {
    *out = pbvs::FromLcm(*message);
  } catch (const std::exception& e) {
    if (latest->rejected++ % 100 == 0) std::cerr << "pbvs_viewer: rejected: " << e.what() << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ProcessSpec spec{
      "pbvs_viewer", kUsage, {"snapshot", "every"}, {"no-display"}, "viewer.yaml"};
  return pbvs::RunProcess(
      spec, argc, argv, [](const pbvs::CommandLine& cli, const std::string& config_path) {
        const pbvs::YamlReader config = pbvs::YamlReader::FromFile(config_path);
        config.RejectUnknownKeys({"camera"});
        const pbvs::CameraConfig camera_config = pbvs::LoadCameraConfig(config.GetPath("camera"));
        const pbvs::PinholeCamera camera(camera_config.intrinsics);
        const std::string snapshot_dir = cli.Get("snapshot", "");
        const int every = cli.GetInt("every", 1, 1);
        const bool display = !cli.Has("no-display") && std::getenv("DISPLAY") != nullptr;
        if (!display && snapshot_dir.empty()) {
          throw std::runtime_error(
              "expected a display ($DISPLAY) or --snapshot DIR, received neither");
        }
        if (!snapshot_dir.empty()) std::filesystem::create_directories(snapshot_dir);

        lcm::LCM lcm(pbvs::ResolveLcmUrl(cli));
        if (!lcm.good()) throw std::runtime_error("cannot open LCM");
        Latest latest;
        lcm.subscribeFunction<pbvs::image_t>(
            "CAMERA_IMAGE",
            +[](const lcm::ReceiveBuffer*, const std::string&, const pbvs::image_t* m, Latest* l) {
              try {
                l->inputs.image = pbvs::FromLcm(*m);
                l->have_image = true;
              } catch (const std::exception& e) {
                if (l->rejected++ % 100 == 0)
                  std::cerr << "pbvs_viewer: rejected image: " << e.what() << "\n";
              }
            },
            &latest);
        lcm.subscribeFunction<pbvs::image_features_t>(
            "IMAGE_FEATURES",
            +[](const lcm::ReceiveBuffer*, const std::string&, const pbvs::image_features_t* m,
                Latest* l) {
              std::optional<pbvs::FeatureFrame> frame;
              Keep(m, &frame, l);
              if (!frame) return;
              l->features_by_utime[frame->utime] = *frame;
              while (l->features_by_utime.size() > 30)
                l->features_by_utime.erase(l->features_by_utime.begin());
            },
            &latest);
        lcm.subscribeFunction<pbvs::image_features_t>(
            "FEATURE_PREDICTION",
            +[](const lcm::ReceiveBuffer*, const std::string&, const pbvs::image_features_t* m,
                Latest* l) { Keep(m, &l->inputs.prediction, l); },
            &latest);
        lcm.subscribeFunction<pbvs::target_pose_t>(
            "TARGET_POSE",
            +[](const lcm::ReceiveBuffer*, const std::string&, const pbvs::target_pose_t* m,
                Latest* l) {
              Keep(m, &l->inputs.pose, l);
              if (!l->inputs.pose) return;
              l->poses_by_utime[l->inputs.pose->utime] = *l->inputs.pose;
              while (l->poses_by_utime.size() > 30)
                l->poses_by_utime.erase(l->poses_by_utime.begin());
            },
            &latest);
        lcm.subscribeFunction<pbvs::target_model_t>(
            "TARGET_MODEL",
            +[](const lcm::ReceiveBuffer*, const std::string&, const pbvs::target_model_t* m,
                Latest* l) { Keep(m, &l->inputs.model, l); },
            &latest);
        lcm.subscribeFunction<pbvs::servo_status_t>(
            "PBVS_STATUS",
            +[](const lcm::ReceiveBuffer*, const std::string&, const pbvs::servo_status_t* m,
                Latest* l) { Keep(m, &l->inputs.servo, l); },
            &latest);
        std::cerr << "pbvs_viewer: camera " << camera_config.intrinsics.width << "x"
                  << camera_config.intrinsics.height << " from " << config_path << ", "
                  << (display ? "X11 display" : "no display")
                  << (snapshot_dir.empty() ? ""
                                           : ", snapshots every " + std::to_string(every) +
                                                 " frames into " + snapshot_dir)
                  << "\n";

        std::unique_ptr<vpDisplayX> window;
        vpImage<vpRGBa> shown;
        int64_t frames = 0, last_drawn_seq = -1, pending_seq = -1, pending_since = 0;
        while (!pbvs::ShutdownRequested()) {
          lcm.handleTimeout(50);
          if (!latest.have_image || latest.inputs.image.seq == last_drawn_seq) continue;
          // Draw the latest image with the features and the pose of that same image (so the
          // reprojection does not lag a moving camera): wait for them up to kFeatureWaitUtime
          // after the image (tracker and estimator answer within a few ms).
          if (latest.inputs.image.seq != pending_seq) {
            pending_seq = latest.inputs.image.seq;
            pending_since = pbvs::MonotonicUtime();
          }
          const auto it = latest.features_by_utime.find(latest.inputs.image.utime);
          const auto pose = latest.poses_by_utime.find(latest.inputs.image.utime);
          if ((it == latest.features_by_utime.end() || pose == latest.poses_by_utime.end()) &&
              pbvs::MonotonicUtime() - pending_since < kFeatureWaitUtime) {
            continue;  // the next message, or the 50 ms receive timeout, wakes the loop
          }
          if (pose != latest.poses_by_utime.end()) latest.inputs.pose = pose->second;
          latest.inputs.features = it == latest.features_by_utime.end()
                                       ? std::nullopt
                                       : std::optional<pbvs::FeatureFrame>(it->second);
          const pbvs::ColorImage picture =
              pbvs::DrawOverlay(latest.inputs, camera, camera_config.X_EC);
          last_drawn_seq = latest.inputs.image.seq;
          ++frames;
          if (!snapshot_dir.empty() && frames % every == 0) {
            pbvs::WritePng(picture,
                           snapshot_dir + "/frame_" + std::to_string(last_drawn_seq) + ".png");
          }
          if (!display) continue;
          shown.resize(static_cast<unsigned int>(picture.height),
                       static_cast<unsigned int>(picture.width));
          for (int i = 0; i < picture.width * picture.height; ++i) {
            shown.bitmap[i] =
                vpRGBa(picture.bgr[3 * i + 2], picture.bgr[3 * i + 1], picture.bgr[3 * i]);
          }
          if (!window) window = std::make_unique<vpDisplayX>(shown, 0, 0, "pbvs_viewer");
          vpDisplay::display(shown);
          vpDisplay::flush(shown);
        }
        std::cerr << "pbvs_viewer: stopped after " << frames << " frames\n";
        return 0;
      });
}
