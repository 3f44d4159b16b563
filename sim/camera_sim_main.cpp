// pbvs_camera_sim: the simulated wrist camera on the bus. Subscribes SIM_ROBOT_TRUTH, and at
// frame_rate renders the target from the true joint angles at each exposure time and
// publishes CAMERA_IMAGE and SIM_TRUTH. All behaviour is in sim/camera/; this file ties it
// to LCM and the clock.

#include <unistd.h>

#include <algorithm>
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

#include "sim/camera/camera_sim.h"
#include "sim/camera/camera_sim_config.h"
#include "sim/camera/frame_writer.h"
#include "sim/camera/joint_truth_buffer.h"
#include "runtime/lcm_url.h"
#include "bus/bus_endpoint.h"
#include "config/command_line.h"
#include "lcm_bridge/image_translators.h"
#include "lcm_bridge/sim_translators.h"
#include "runtime/rate_limited_log.h"
#include "runtime/process.h"
#include "lcm_bridge/channels.h"

namespace {

constexpr const char* kName = "pbvs_camera_sim";
constexpr const char* kTruthChannel = pbvs::kSimRobotTruthChannel;
constexpr const char* kImageChannel = pbvs::kCameraImageChannel;
constexpr const char* kSimTruthChannel = pbvs::kSimTruthChannel;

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
  --mode MODE          markers: dots (default from the config) or apriltag; chessboard
                       renders a calibration chessboard instead of the target
                       (board_inner_corners, board_square; for pbvs_calibrate_camera)
  --save-frames DIR    also write every published image as DIR/frame_<seq>.png
  --occlude S:D[,S:D]  fault injection: cover the lens (uniform grey images, no feature
                       visible) from S s after the first frame for D s
  --help               this text

Images are 307 kB LCM messages, more than Linux's default socket receive buffer, so every
process on the LCM group that receives them (tracker, viewer, lcm-logger, this sim itself)
needs a larger one: allow it once per boot with
  sudo sysctl -w net.core.rmem_max=8388608
and use the URL option recv_buf_size, e.g.
  LCM_DEFAULT_URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608'
Without it LCM drops whole images (and other messages queued behind them).
)";

// Passes SIM_ROBOT_TRUTH through the bus gate (bounds, authentication, stamps, one
// publisher) before the joint buffer sees it; refusals are counted and logged.
class TruthSubscriber {
 public:
  TruthSubscriber(pbvs::JointTruthBuffer* buffer, pbvs::BusGate* gate, pbvs::RateLimitedLog* log)
      : buffer_(buffer), gate_(gate), log_(log) {
    gate_->Watch(kTruthChannel);
  }

  void OnMessage(const lcm::ReceiveBuffer* message, const std::string& channel) {
    const pbvs::Admission<pbvs::sim_robot_truth_t> admission =
        gate_->Admit<pbvs::sim_robot_truth_t>(channel, message->data,
                                              static_cast<std::size_t>(message->data_size),
                                              pbvs::NowUtime());
    if (!admission.note.empty()) std::cerr << kName << ": " << admission.note << std::endl;
    try {
      if (!admission) throw std::invalid_argument(admission.reason);
      buffer_->Add(pbvs::FromLcm(*admission.message));
    } catch (const std::invalid_argument& e) {
      if (admission) gate_->CountInvalid(channel, std::string(channel) + ": " + e.what());
      ++rejected_;
      log_->Log(std::string("truth_") + pbvs::ToString(admission ? pbvs::BusRefusal::kInvalid
                                                                  : admission.refusal),
                std::string("rejected a SIM_ROBOT_TRUTH message: ") + e.what(),
                pbvs::MonotonicUtime());
    }
  }
  int64_t rejected() const { return rejected_; }

 private:
  pbvs::JointTruthBuffer* buffer_;
  pbvs::BusGate* gate_;
  pbvs::RateLimitedLog* log_;
  int64_t rejected_ = 0;
};

// --occlude START:DURATION[,START:DURATION...]: seconds after the first frame, for how long
// the lens is covered.
struct Occlusion {
  std::vector<std::pair<double, double>> spans;  // start, duration (s)
  bool Covers(double since_first_s) const {
    for (const auto& [start, duration] : spans) {
      if (since_first_s >= start && since_first_s < start + duration) return true;
    }
    return false;
  }
  std::string Describe() const {
    std::ostringstream out;
    for (const auto& [start, duration] : spans) {
      out << (out.tellp() > 0 ? ", " : "") << "from " << start << " s for " << duration << " s";
    }
    return out.str();
  }
};

Occlusion ParseOcclusion(const std::string& text) {
  Occlusion occlusion;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const std::size_t colon = item.find(':');
    double start = 0.0, duration = 0.0;
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no colon");
      std::size_t used = 0;
      start = std::stod(item.substr(0, colon), &used);
      if (used != colon) throw std::invalid_argument("start");
      const std::string rest = item.substr(colon + 1);
      duration = std::stod(rest, &used);
      if (used != rest.size()) throw std::invalid_argument("duration");
    } catch (const std::exception&) {
      throw pbvs::CommandLineError(
          "--occlude: expected START:DURATION[,START:DURATION...] in seconds (e.g. 12:3), "
          "received '" + text + "'");
    }
    if (!(start >= 0.0) || !(duration > 0.0)) {
      throw pbvs::CommandLineError(
          "--occlude: expected START >= 0 and DURATION > 0 s, received '" + item + "'");
    }
    occlusion.spans.emplace_back(start, duration);
  }
  if (occlusion.spans.empty()) {
    throw pbvs::CommandLineError("--occlude: expected START:DURATION, received ''");
  }
  return occlusion;
}

void Publish(lcm::LCM* lcm, const pbvs::BusEvent& event, bool* ok) {
  *ok = lcm->publish(event.channel, event.data.data(), static_cast<unsigned>(event.data.size())) == 0;
}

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
  const pbvs::CameraIntrinsics& size = config.camera.intrinsics;
  pbvs::BusGateOptions gate_options = pbvs::ForJoints(config.bus.gate, sim.arm().num_joints());
  gate_options = pbvs::ForCamera(gate_options, size.width, size.height);
  pbvs::BusEndpoint endpoint = pbvs::BusEndpoint::FromEnvironment(
      {kName, static_cast<int>(getpid()), gate_options, config.bus.health_period_s, 0},
      pbvs::NowUtime());
  TruthSubscriber subscriber(&buffer, &endpoint.gate(), &log);
  lcm.subscribe(kTruthChannel, &TruthSubscriber::OnMessage, &subscriber);
  const Occlusion occlusion =
      cli.Has("occlude") ? ParseOcclusion(cli.Get("occlude", "")) : Occlusion();

  const pbvs::CameraIntrinsics& k = config.camera.intrinsics;
  std::cerr << kName << ": " << pbvs::MarkerModeName(config.scene.mode) << " mode, " << k.width
            << "x" << k.height << " at " << config.frame_rate << " Hz, supersampling "
            << config.renderer.supersampling << ", noise " << config.sensor.noise_std
            << " grey levels, renderer " << sim.renderer().gl_description() << ", config "
            << config_path << ", LCM " << lcm_url << ": " << kTruthChannel << " -> "
            << kImageChannel << ", " << kSimTruthChannel
            << (writer ? ", saving frames to " + writer->directory() : std::string()) << "\n"
            << pbvs::CameraSimConfigToYaml(config) << kName << ": " << endpoint.Describe() << "\n"
            << pbvs::BusConfigToYaml(config.bus) << std::flush;
  if (!occlusion.spans.empty()) {
    std::cerr << kName << ": --occlude: the lens is covered (uniform grey images, no feature "
              << "visible) " << occlusion.Describe() << " after the first frame" << std::endl;
  }

  const int64_t period_utime = std::llround(1e6 / config.frame_rate);
  const int64_t delay_utime = std::llround(config.exposure_delay * 1e6);
  const int64_t timeout_utime = std::llround(config.truth_timeout * 1e6);
  Counters counters, reported;
  int64_t report_utime = pbvs::MonotonicUtime();
  int64_t tick_utime = pbvs::MonotonicUtime();
  int64_t seq = 0;
  int64_t first_frame_utime = -1;
  bool covered = false;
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
      pbvs::CameraFrame frame = sim.Capture(*q, exposure_utime, seq++);
      counters.render_seconds += 1e-6 * static_cast<double>(pbvs::MonotonicUtime() - start_utime);
      if (first_frame_utime < 0) first_frame_utime = exposure_utime;
      const bool cover = occlusion.Covers(1e-6 * static_cast<double>(exposure_utime - first_frame_utime));
      if (cover != covered) {
        std::cerr << kName << ": --occlude: lens " << (cover ? "covered" : "uncovered")
                  << " at frame " << frame.image.seq << std::endl;
        covered = cover;
      }
      if (cover) {
        std::fill(frame.image.pixels.begin(), frame.image.pixels.end(), uint8_t{128});
        std::fill(frame.truth.visible.begin(), frame.truth.visible.end(), false);
      }
      bool image_ok = false;
      bool truth_ok = false;
      Publish(&lcm, endpoint.Encode(kImageChannel, pbvs::ToLcm(frame.image)), &image_ok);
      Publish(&lcm, endpoint.Encode(kSimTruthChannel, pbvs::ToLcm(frame.truth)), &truth_ok);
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

    if (auto health = endpoint.HealthIfDue(covered ? "lens covered (--occlude)" : "",
                                           pbvs::NowUtime())) {
      bool ok = false;
      Publish(&lcm, *health, &ok);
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
  return pbvs::RunProcess(
      {kName, kUsage, {"mode", "save-frames", "occlude"}, {}, "camera_sim.yaml"}, argc, argv, Run);
}
