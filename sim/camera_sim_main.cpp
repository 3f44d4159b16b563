// pbvs_camera_sim: the simulated wrist camera on the bus. Subscribes SIM_ROBOT_TRUTH, and at
// frame_rate renders the target from the true joint angles at each exposure time and
// publishes CAMERA_IMAGE and SIM_TRUTH. All behaviour is in sim/camera/; this file ties it
// to LCM and the clock.

#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "camera/camera_sim.h"
#include "camera/camera_sim_config.h"
#include "camera/frame_writer.h"
#include "camera/joint_truth_buffer.h"
#include "camera/lcm_url.h"
#include "lcm_bridge/image_translators.h"
#include "lcm_bridge/lcm_codec.h"
#include "lcm_bridge/sim_translators.h"
#include "robot/rate_limited_log.h"
#include "runtime/process.h"

namespace {

constexpr const char* kName = "pbvs_camera_sim";
constexpr const char* kTruthChannel = "SIM_ROBOT_TRUTH";
constexpr const char* kImageChannel = "CAMERA_IMAGE";
constexpr const char* kSimTruthChannel = "SIM_TRUTH";

constexpr int64_t kTruthHistoryUtime = 2000000;    // us of joint truth kept
constexpr int64_t kLogIntervalUtime = 2000000;     // us between repeats of one warning
constexpr int64_t kReportIntervalUtime = 10000000; // us between status lines

constexpr const char* kUsage = R"(usage: pbvs_camera_sim [options]

The simulated wrist camera: renders the target (config/target.yaml, placed by X_BO) from the
true joint angles on SIM_ROBOT_TRUTH, offscreen with OSMesa, and publishes CAMERA_IMAGE
(640 x 480 GRAY8, utime = exposure time) and SIM_TRUTH (the true pose and feature pixels) at
frame_rate. A frame whose exposure time the joint truth does not bracket is skipped and
counted. Stops with SIGINT / SIGTERM.

options:
  --config FILE        camera sim config (default: config/camera_sim.yaml)
  --lcm-url URL        LCM URL (default: $LCM_DEFAULT_URL, else LCM's default); for a udpm
                       URL without recv_buf_size, recv_buf_size=8388608 is added
  --mode MODE          markers: dots (default from the config) or apriltag
  --save-frames DIR    also write every published image as DIR/frame_<seq>.png
  --help               this text

Images are 307 kB LCM messages, more than Linux's default socket receive buffer, so every
process on the LCM group that receives them (tracker, viewer, lcm-logger, this sim itself)
needs a larger one: allow it once per boot with
  sudo sysctl -w net.core.rmem_max=8388608
and use the URL option recv_buf_size, e.g.
  LCM_DEFAULT_URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608'
Without it LCM drops whole images (and other messages queued behind them).
)";

// Decodes SIM_ROBOT_TRUTH itself (rather than letting LCM decode) so that a malformed
// message is counted and logged, not only printed by LCM.
class TruthSubscriber {
 public:
  TruthSubscriber(pbvs::JointTruthBuffer* buffer, pbvs::RateLimitedLog* log)
      : buffer_(buffer), log_(log) {}

  void OnMessage(const lcm::ReceiveBuffer* message, const std::string& /*channel*/) {
    try {
      buffer_->Add(pbvs::FromLcm(pbvs::DecodeLcm<pbvs::sim_robot_truth_t>(
          message->data, message->data_size)));
    } catch (const std::invalid_argument& e) {
      ++rejected_;
      log_->Log("truth", std::string("rejected a SIM_ROBOT_TRUTH message: ") + e.what(),
                pbvs::MonotonicUtime());
    }
  }
  int64_t rejected() const { return rejected_; }

 private:
  pbvs::JointTruthBuffer* buffer_;
  pbvs::RateLimitedLog* log_;
  int64_t rejected_ = 0;
};

// Receives messages until the monotonic deadline (us), or sooner once done() holds.
void HandleUntil(lcm::LCM* lcm, int64_t deadline_utime, const std::function<bool()>& done) {
  while (!pbvs::ShutdownRequested() && !(done && done())) {
    const int64_t remaining_utime = deadline_utime - pbvs::MonotonicUtime();
    if (remaining_utime <= 0) return;
    const int timeout_ms = static_cast<int>(std::max<int64_t>(1, (remaining_utime + 999) / 1000));
    // A signal interrupts the wait; LCM then returns and the loop sees the request.
    if (lcm->handleTimeout(timeout_ms) < 0 && !pbvs::ShutdownRequested()) {
      throw std::runtime_error("LCM receive failed");
    }
  }
}

struct Counters {
  int64_t published = 0;
  int64_t skipped_no_truth = 0;
  int64_t publish_failures = 0;
  int64_t late_ticks = 0;
  int64_t save_failures = 0;
  double render_seconds = 0.0;
};

std::string Report(const Counters& now, const Counters& before, double seconds,
                   int64_t rejected_truth) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1);
  const int64_t frames = now.published - before.published;
  out << "published " << now.published << " frames (" << frames / std::max(seconds, 1e-9)
      << " Hz lately, render " << std::setprecision(2)
      << (frames > 0 ? 1e3 * (now.render_seconds - before.render_seconds) / frames : 0.0)
      << " ms/frame), skipped " << now.skipped_no_truth << " (no truth), publish failures "
      << now.publish_failures << ", late ticks " << now.late_ticks << ", rejected truth "
      << rejected_truth;
  if (now.save_failures > 0) out << ", unsaved frames " << now.save_failures;
  return out.str();
}

int Run(const pbvs::CommandLine& cli, const std::string& config_path) {
  pbvs::CameraSimConfig config = pbvs::LoadCameraSimConfig(config_path);
  if (cli.Has("mode")) {
    try {
      config.scene.mode = pbvs::ParseMarkerMode(cli.Get("mode", ""));
    } catch (const std::invalid_argument& e) {
      throw pbvs::CommandLineError(std::string("--mode: ") + e.what());
    }
  }
  std::unique_ptr<pbvs::FrameWriter> writer;
  if (cli.Has("save-frames")) {
    writer = std::make_unique<pbvs::FrameWriter>(cli.Get("save-frames", ""));
  }
  pbvs::CameraSim sim(config);  // builds the scene: a target the mode cannot render throws

  const std::string lcm_url = pbvs::WithReceiveBufferSize(pbvs::ResolveLcmUrl(cli));
  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) throw std::runtime_error("cannot open LCM at '" + lcm_url + "'");
  pbvs::RateLimitedLog log(
      [](const std::string& line) { std::cerr << kName << ": " << line << std::endl; },
      kLogIntervalUtime);
  pbvs::JointTruthBuffer buffer(sim.arm().num_joints(), kTruthHistoryUtime,
                                std::llround(config.max_truth_gap * 1e6));
  TruthSubscriber subscriber(&buffer, &log);
  lcm.subscribe(kTruthChannel, &TruthSubscriber::OnMessage, &subscriber);

  const pbvs::CameraIntrinsics& k = config.camera.intrinsics;
  std::cerr << kName << ": " << pbvs::MarkerModeName(config.scene.mode) << " mode, " << k.width
            << "x" << k.height << " at " << config.frame_rate << " Hz, supersampling "
            << config.renderer.supersampling << ", noise " << config.sensor.noise_std
            << " grey levels, renderer " << sim.renderer().gl_description() << ", config "
            << config_path << ", LCM " << lcm_url << ": " << kTruthChannel << " -> "
            << kImageChannel << ", " << kSimTruthChannel
            << (writer ? ", saving frames to " + writer->directory() : std::string()) << "\n"
            << pbvs::CameraSimConfigToYaml(config) << std::flush;

  const int64_t period_utime = std::llround(1e6 / config.frame_rate);
  const int64_t delay_utime = std::llround(config.exposure_delay * 1e6);
  const int64_t timeout_utime = std::llround(config.truth_timeout * 1e6);
  Counters counters, reported;
  int64_t report_utime = pbvs::MonotonicUtime();
  int64_t tick_utime = pbvs::MonotonicUtime();
  int64_t seq = 0;
  while (!pbvs::ShutdownRequested()) {
    HandleUntil(&lcm, tick_utime, nullptr);  // receive truth until the frame is due
    if (pbvs::ShutdownRequested()) break;
    const int64_t exposure_utime = pbvs::NowUtime() - delay_utime;
    HandleUntil(&lcm, pbvs::MonotonicUtime() + timeout_utime,
                [&] { return buffer.Covers(exposure_utime); });
    const std::optional<Eigen::VectorXd> q = buffer.Interpolate(exposure_utime);
    if (!q) {
      ++counters.skipped_no_truth;
      log.Log("skip", "skipped a frame: " + buffer.WhyNotCovered(exposure_utime),
              pbvs::MonotonicUtime());
    } else {
      const int64_t start_utime = pbvs::MonotonicUtime();
      const pbvs::CameraFrame frame = sim.Capture(*q, exposure_utime, seq++);
      counters.render_seconds += 1e-6 * static_cast<double>(pbvs::MonotonicUtime() - start_utime);
      const pbvs::image_t image = pbvs::ToLcm(frame.image);
      const pbvs::sim_truth_t truth = pbvs::ToLcm(frame.truth);
      const bool image_ok = lcm.publish(kImageChannel, &image) == 0;
      const bool truth_ok = lcm.publish(kSimTruthChannel, &truth) == 0;
      if (image_ok && truth_ok) {
        ++counters.published;
      } else {
        ++counters.publish_failures;
        log.Log("publish", std::string("publishing frame ") + std::to_string(frame.image.seq) +
                               " failed on " + (image_ok ? kSimTruthChannel : kImageChannel),
                pbvs::MonotonicUtime());
      }
      if (writer) {
        try {
          writer->Write(frame.image);
        } catch (const std::runtime_error& e) {
          ++counters.save_failures;
          log.Log("save", e.what(), pbvs::MonotonicUtime());
        }
      }
    }

    tick_utime += period_utime;
    const int64_t now_utime = pbvs::MonotonicUtime();
    if (now_utime >= tick_utime + period_utime) {
      // Fell a whole frame behind (machine stalled): drop the missed ticks, keep the phase.
      const int64_t missed = (now_utime - tick_utime) / period_utime;
      counters.late_ticks += missed;
      tick_utime += missed * period_utime;
      log.Log("late", "fell behind the frame schedule; dropped " + std::to_string(missed) +
                          " frame tick(s)", now_utime);
    }
    if (now_utime - report_utime >= kReportIntervalUtime) {
      std::cerr << kName << ": "
                << Report(counters, reported, 1e-6 * (now_utime - report_utime),
                          subscriber.rejected())
                << std::endl;
      reported = counters;
      report_utime = now_utime;
    }
  }
  std::cerr << kName << ": stopping; "
            << Report(counters, reported, 1e-6 * (pbvs::MonotonicUtime() - report_utime),
                      subscriber.rejected())
            << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  pbvs::ProcessSpec spec;
  spec.name = kName;
  spec.usage = kUsage;
  spec.value_flags = {"mode", "save-frames"};
  spec.default_config = "camera_sim.yaml";
  return pbvs::RunProcess(spec, argc, argv, Run);
}
