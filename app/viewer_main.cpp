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

#include <optional>

#include "bus/bus_gate.h"
#include "bus/bus_key.h"
#include "config/bus_config.h"
#include "config/camera_config.h"
#include "lcm_bridge/feature_translators.h"
#include "lcm_bridge/image_translators.h"
#include "lcm_bridge/servo_translators.h"
#include "lcm_bridge/target_translators.h"
#include "runtime/process.h"
#include "viewer/overlay.h"
#include "lcm_bridge/channels.h"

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

// Every message passes the bus gate (bounds, stamps; authentication when the run's key is
// at hand) before the viewer keeps it.
class Receiver {
 public:
  Receiver(pbvs::BusGate* gate, Latest* latest) : gate_(gate), latest_(latest) {}

  void OnMessage(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
    const int64_t now = pbvs::NowUtime();
    const void* data = buffer->data;
    const std::size_t size = static_cast<std::size_t>(buffer->data_size);
    Latest* l = latest_;
    if (channel == pbvs::kCameraImageChannel) {
      if (auto image = Take<pbvs::image_t, pbvs::GrayImage>(channel, data, size, now)) {
        l->inputs.image = std::move(*image);
        l->have_image = true;
      }
    } else if (channel == pbvs::kImageFeaturesChannel) {
      if (auto frame = Take<pbvs::image_features_t, pbvs::FeatureFrame>(channel, data, size, now)) {
        l->features_by_utime[frame->utime] = *frame;
        while (l->features_by_utime.size() > 30) l->features_by_utime.erase(l->features_by_utime.begin());
      }
    } else if (channel == pbvs::kFeaturePredictionChannel) {
      if (auto frame = Take<pbvs::image_features_t, pbvs::FeatureFrame>(channel, data, size, now)) {
        l->inputs.prediction = std::move(*frame);
      }
    } else if (channel == pbvs::kTargetPoseChannel) {
      if (auto pose = Take<pbvs::target_pose_t, pbvs::PoseEstimate>(channel, data, size, now)) {
        l->inputs.pose = *pose;
        l->poses_by_utime[pose->utime] = *pose;
        while (l->poses_by_utime.size() > 30) l->poses_by_utime.erase(l->poses_by_utime.begin());
      }
    } else if (channel == pbvs::kTargetModelChannel) {
      if (auto model = Take<pbvs::target_model_t, pbvs::ModelEstimate>(channel, data, size, now)) {
        l->inputs.model = std::move(*model);
      }
    } else if (channel == pbvs::kServoStatusChannel) {
      if (auto servo = Take<pbvs::servo_status_t, pbvs::ServoStatus>(channel, data, size, now)) {
        l->inputs.servo = std::move(*servo);
      }
    }
  }

 private:
  template <typename Message, typename Value>
  std::optional<Value> Take(const std::string& channel, const void* data, std::size_t size,
                            int64_t now) {
    const pbvs::Admission<Message> admission = gate_->Admit<Message>(channel, data, size, now);
    try {
      if (!admission) throw std::invalid_argument(admission.reason);
      return pbvs::FromLcm(*admission.message);
    } catch (const std::exception& e) {
      if (admission) gate_->CountInvalid(channel, e.what());
      if (latest_->rejected++ % 100 == 0) std::cerr << "pbvs_viewer: rejected: " << e.what() << "\n";
      return std::nullopt;
    }
  }

  pbvs::BusGate* gate_;
  Latest* latest_;
};

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ProcessSpec spec{
      "pbvs_viewer", kUsage, {"snapshot", "every"}, {"no-display"}, "viewer.yaml"};
  return pbvs::RunProcess(
      spec, argc, argv, [](const pbvs::CommandLine& cli, const std::string& config_path) {
        const pbvs::YamlReader config = pbvs::YamlReader::FromFile(config_path);
        config.RejectUnknownKeys({"bus", "camera"});
        const pbvs::BusConfig bus = pbvs::BusConfigOf(config);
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
        // A display-only tool: it checks authentication when the run's key is at hand, and
        // otherwise shows what arrives (saying so), bounded and stamp-checked either way.
        std::string why;
        const std::optional<pbvs::BusKey> key = pbvs::LoadBusKeyFromEnvironment(&why);
        pbvs::BusGateOptions gate_options = pbvs::ForCamera(
            bus.gate, camera_config.intrinsics.width, camera_config.intrinsics.height);
        gate_options.require_authentication = key.has_value();
        pbvs::BusGate gate(gate_options, key, why);
        if (!key) std::cerr << "pbvs_viewer: " << why << ": showing unauthenticated messages\n";
        Receiver receiver(&gate, &latest);
        for (const char* channel : {pbvs::kCameraImageChannel, pbvs::kImageFeaturesChannel, pbvs::kFeaturePredictionChannel,
                                    pbvs::kTargetPoseChannel, pbvs::kTargetModelChannel, pbvs::kServoStatusChannel}) {
          lcm.subscribe(channel, &Receiver::OnMessage, &receiver);
        }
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
