// pbvs_camera: a real camera (or a recording of one) on the bus as CAMERA_IMAGE. The source
// is read on a capture thread into a one-frame slot (latest_frame.h); this thread checks,
// numbers and stamps each frame (camera_driver.h) and publishes it (camera_bus.h). All
// behaviour is in lib/camera_driver/; this file ties it to LCM, the thread and the clock.

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include <lcm/lcm-cpp.hpp>

#include "camera_driver/camera_bus.h"
#include "camera_driver/camera_driver.h"
#include "camera_driver/frame_source.h"
#include "camera_driver/latest_frame.h"
#include "camera_driver/source_spec.h"
#include "config/bus_config.h"
#include "config/camera_config.h"
#include "runtime/lcm_url.h"
#include "runtime/process.h"
#include "runtime/rate_limited_log.h"

namespace {

constexpr const char* kName = "pbvs_camera";
constexpr int64_t kLogIntervalUtime = 2000000;      // us between repeats of one warning
constexpr int64_t kReportIntervalUtime = 10000000;  // us between status lines
constexpr int kExitStalled = 3;

constexpr const char* kUsage = R"(usage: pbvs_camera --source KIND:WHERE [options]

A real camera on the bus: publishes CAMERA_IMAGE (GRAY8, utime = the middle of the
exposure in the bus clock, seq = the source's frame number) from
  v4l2:/dev/video0        a V4L2 device (ViSP vpV4l2Grabber; stamps from the kernel's buffer)
  dc1394:0 | dc1394:0xGUID an IEEE 1394 camera (ViSP vp1394TwoGrabber; libdc1394's stamps)
  gstreamer:PIPELINE      a GStreamer pipeline ending in appsink (stamped on receipt)
  file:VIDEO              a video file, played at playback_rate_hz (stamped at playback)
  folder:DIR              the images of a folder in name order, played the same way
A live camera publishes only its newest frame (no stale buffered frame reaches the bus);
the frames it overwrote are counted. Every image must have camera.yaml's size: another
size stops the process with the two sizes. A live source silent for stall_timeout_s, or a
recording that ends (without --loop), stops it with a message. Stops with SIGINT / SIGTERM.

options:
  --source KIND:WHERE  the camera (required)
  --config FILE        camera driver config (default: config/camera_driver.yaml), which
                       names camera.yaml and bus.yaml
  --rate HZ            recordings: playback rate (default: the config's playback_rate_hz)
  --loop               recordings: start again at the end
  --lcm-url URL        LCM URL (default: $LCM_DEFAULT_URL, else LCM's default)
  --help               this text

exit status: 0 stopped or the recording ended, 1 an error (the message says which),
2 a bad command line, 3 the live source stalled.
)";

void Publish(lcm::LCM* lcm, const pbvs::BusEvent& event) {
  lcm->publish(event.channel, event.data.data(), static_cast<unsigned>(event.data.size()));
}

// Reads the source until it ends, fails or the process stops; a recording with `loop` is
// opened again at its end.
void Capture(const pbvs::SourceSpec& spec, std::unique_ptr<pbvs::FrameSource> source, bool loop,
             pbvs::LatestFrame* slot, std::atomic<int64_t>* captured) {
  try {
    while (!pbvs::ShutdownRequested()) {
      std::optional<pbvs::CapturedFrame> frame = source->Next();
      if (!frame) {
        if (loop && !spec.live()) {
          source = pbvs::OpenFrameSource(spec);
          continue;
        }
        slot->Close("");
        return;
      }
      pbvs::CapturedAt at{std::move(*frame), pbvs::NowUtime(), pbvs::MonotonicUtime()};
      ++*captured;
      if (!slot->Put(std::move(at))) return;
    }
  } catch (const std::exception& e) {
    slot->Close(e.what());
    return;
  }
  slot->Close("");
}

int Run(const pbvs::CommandLine& cli, const std::string& config_path) {
  if (!cli.Has("source")) {
    throw pbvs::CommandLineError("--source: expected KIND:WHERE (e.g. v4l2:/dev/video0), received none");
  }
  pbvs::SourceSpec spec;
  try {
    spec = pbvs::ParseSourceSpec(cli.Get("source", ""));
  } catch (const std::invalid_argument& e) {
    throw pbvs::CommandLineError(e.what());
  }
  pbvs::CameraDriverConfig config = pbvs::LoadCameraDriverConfig(config_path);
  config.options.playback_rate_hz = cli.GetDouble("rate", config.options.playback_rate_hz);
  config.options.loop = config.options.loop || cli.Has("loop");
  config.options.Validate();
  const pbvs::CameraIntrinsics& k = config.camera.intrinsics;
  pbvs::CameraDriver driver(k, config.options);
  std::unique_ptr<pbvs::FrameSource> source = pbvs::OpenFrameSource(spec);
  const std::string described = source->Describe();

  const std::string lcm_url = pbvs::WithReceiveBufferSize(pbvs::ResolveLcmUrl(cli));
  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) throw std::runtime_error("cannot open LCM at '" + lcm_url + "'");
  pbvs::BusEndpoint endpoint = pbvs::BusEndpoint::FromEnvironment(
      {kName, static_cast<int>(getpid()), pbvs::ForCamera(config.bus.gate, k.width, k.height),
       config.bus.health_period_s, 0},
      pbvs::NowUtime());
  pbvs::CameraBus bus(&endpoint, &driver, described);
  pbvs::RateLimitedLog log(&std::cerr, std::string(kName) + ": ", kLogIntervalUtime);
  std::cerr << kName << ": " << described << ", " << k.width << "x" << k.height
            << " expected (camera " << config.camera_file << "), "
            << (spec.live() ? "live: the newest frame only"
                            : "recording at " + std::to_string(config.options.playback_rate_hz) +
                                  " Hz" + (config.options.loop ? ", looped" : ""))
            << "; exposure = stamp - " << config.options.clock.exposure_to_stamp_s
            << " s; config " << config_path << ", LCM " << lcm_url << " -> CAMERA_IMAGE\n"
            << kName << ": " << endpoint.Describe() << std::endl;

  pbvs::LatestFrame slot(/*overwrite=*/spec.live());
  std::atomic<int64_t> captured{0};
  std::thread capture(Capture, spec, std::move(source), config.options.loop, &slot, &captured);
  // The capture thread may be blocked inside a driver that stalled: it is not joined then.
  struct Joiner {
    std::thread* thread;
    pbvs::LatestFrame* slot;
    bool detach = false;
    ~Joiner() {
      slot->Close("");  // releases a capture thread waiting to hand over a frame
      detach ? thread->detach() : thread->join();
    }
  } joiner{&capture, &slot};

  const int64_t stall_us = std::llround(1e6 * config.options.stall_timeout_s);
  const int64_t period_us = std::llround(1e6 / config.options.playback_rate_hz);
  int64_t last_frame_us = pbvs::MonotonicUtime();
  int64_t next_tick_us = last_frame_us;
  int64_t report_us = last_frame_us;
  int64_t sequence = 0;
  int status = 0;
  std::string waiting = "waiting for the first frame";
  while (!pbvs::ShutdownRequested()) {
    if (!spec.live()) {
      // A recording: one frame per playback tick, stamped with the tick's time.
      const int64_t sleep_us = next_tick_us - pbvs::MonotonicUtime();
      if (sleep_us > 0) std::this_thread::sleep_for(std::chrono::microseconds(sleep_us));
      next_tick_us += period_us;
    }
    std::optional<pbvs::CapturedAt> at = slot.Take(std::min<int64_t>(stall_us, 100000));
    const int64_t now_us = pbvs::MonotonicUtime();
    if (at) {
      last_frame_us = now_us;
      waiting.clear();
      if (!spec.live()) {
        at->frame.clock = pbvs::StampClock::kNone;
        at->bus_utime = pbvs::NowUtime();
        at->monotonic_us = now_us;
      }
      std::string why;
      const std::optional<pbvs::GrayImage> image = driver.Accept(*at, sequence++, &why);
      if (image) {
        if (const std::optional<pbvs::BusEvent> event = bus.Encode(*image, &why)) {
          Publish(&lcm, *event);
        }
      }
      if (!why.empty()) log.Log("refused", why, now_us);
    } else if (slot.closed()) {
      const std::string reason = slot.close_reason();
      if (!reason.empty()) throw std::runtime_error(reason);
      std::cerr << kName << ": the source ended after " << captured.load() << " frames"
                << std::endl;
      break;
    } else if (now_us - last_frame_us >= stall_us) {
      std::cerr << kName << ": no frame from " << described << " for "
                << config.options.stall_timeout_s
                << " s (stall_timeout_s): stopping (is the camera connected and streaming?)"
                << std::endl;
      joiner.detach = true;
      status = kExitStalled;
      break;
    } else if (sequence > 0) {
      waiting = "waiting for a frame (none for " +
                std::to_string((now_us - last_frame_us) / 1000) + " ms)";
    }
    bus.counters().captured = captured.load();
    bus.counters().overwritten = slot.overwritten();
    if (const std::optional<pbvs::BusEvent> health = bus.HealthIfDue(waiting, pbvs::NowUtime())) {
      Publish(&lcm, *health);
    }
    lcm.handleTimeout(0);  // nothing subscribed: keeps LCM's socket drained
    if (now_us - report_us >= kReportIntervalUtime) {
      std::cerr << kName << ": " << bus.Summary() << std::endl;
      report_us = now_us;
    }
  }
  slot.Close("");
  bus.counters().captured = captured.load();
  bus.counters().overwritten = slot.overwritten();
  std::cerr << kName << ": stopping; " << bus.Summary() << std::endl;
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  return pbvs::RunProcess(
      {kName, kUsage, {"source", "rate"}, {"loop"}, "camera_driver.yaml"}, argc, argv, Run);
}
