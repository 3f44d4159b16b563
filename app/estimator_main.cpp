// pbvs_estimator: the decoupled EKF on the bus. Subscribes IMAGE_FEATURES and ROBOT_STATUS,
// publishes TARGET_POSE (every processed frame), TARGET_MODEL (after every model change) and
// FEATURE_PREDICTION (for the next frame). The logic is lib/estimator_node/; this file only
// ties it to LCM and the clock. With --replay it re-runs a recorded log instead, offline.

#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include <unistd.h>

#include "bus/bus_endpoint.h"
#include "config/camera_config.h"
#include "config/estimator_config.h"
#include "estimator_node/estimator_bus.h"
#include "estimator_node/estimator_node_config.h"
#include "estimator_node/node_report.h"
#include "bus/log_replay.h"
#include "runtime/rate_limited_log.h"
#include "runtime/live_bus.h"
#include "runtime/process.h"

namespace {

constexpr const char* kName = "pbvs_estimator";
constexpr int64_t kReportIntervalUtime = 5000000;  // the periodic status line, us
// Bounds the reaction to SIGINT / SIGTERM and the lateness of a frame's wait deadline.
constexpr int kReceiveTimeoutMs = 5;

constexpr const char* kUsage = R"(usage: pbvs_estimator [options]

The decoupled EKF of Deng, Wilson and Janabi-Sharifi (2005) on the bus: pairs every
IMAGE_FEATURES frame with the ROBOT_STATUS joints interpolated at its exposure time, runs the
pose EKF every frame and the model EKF every N frames, and publishes TARGET_POSE,
TARGET_MODEL and FEATURE_PREDICTION. Stops with SIGINT / SIGTERM.

options:
  --config FILE    node config (default: config/estimator_node.yaml), naming the camera,
                   robot, target and estimator configs
  --lcm-url URL    LCM URL (default: $LCM_DEFAULT_URL, else LCM's default)
  Bus key: $PBVS_BUS_KEY_FILE (sim/launch.sh creates one per run); without it every input
  is refused and the outputs are unsigned, and the process says so.
  --replay LOG     instead of the bus, re-run the ROBOT_STATUS and IMAGE_FEATURES of a
                   recorded log, as fast as possible, with the log's timestamps as the clock
  --out OUTLOG     with --replay: the log to write TARGET_POSE / TARGET_MODEL /
                   FEATURE_PREDICTION to (required)
  --copy-input     with --replay: also copy the input log's other events to OUTLOG
  --quiet          with --replay: only the summary
  --bus-key FILE   with --replay: the run's bus key, so the replay refuses what the live
                   estimator refused (default: bus.key beside LOG if there, else no
                   authentication, with a warning)
  --help           this text
)";

std::string Labels(const std::vector<int>& labels) {
  std::string text;
  for (const int label : labels) text += (text.empty() ? "" : ", ") + std::to_string(label);
  return text;
}

void PrintStart(const pbvs::EstimatorNodeConfig& config, const std::string& config_path,
                const std::string& io) {
  std::cerr << kName << ": config " << config_path << " (camera " << config.camera_file
            << ", robot " << config.robot_file << " with " << config.robot.arm.joints.size()
            << " joints, target " << config.target_file << " labels {"
            << Labels(config.target.labels) << "}, estimator " << config.estimator_file << "); "
            << io << "\n"
            << "# camera\n"
            << pbvs::CameraConfigToYaml(config.camera) << "# estimator\n"
            << pbvs::EstimatorOptionsToYaml(config.estimator) << "# node\n"
            << pbvs::EstimatorNodeOptionsToYaml(config.node) << std::flush;
}

// The estimator's gate: bus.yaml narrowed to the robot's joint count.
pbvs::BusGateOptions EstimatorGateOptions(const pbvs::EstimatorNodeConfig& config) {
  return pbvs::ForJoints(config.bus.gate, static_cast<int>(config.robot.arm.joints.size()));
}

int Replay(const pbvs::CommandLine& cli, const pbvs::EstimatorNodeConfig& config,
           const std::string& config_path) {
  if (!cli.Has("out")) throw pbvs::CommandLineError("--replay needs --out OUTLOG");
  const std::string input = cli.Get("replay", "");
  const std::string output = cli.Get("out", "");
  const bool quiet = cli.Has("quiet");
  if (!quiet) PrintStart(config, config_path, "replaying " + input + " -> " + output);
  pbvs::EstimatorNode node = pbvs::MakeEstimatorNode(config);
  pbvs::RateLimitedLog log(quiet ? nullptr : &std::cerr, std::string(kName) + ": ");
  std::string warning;
  pbvs::BusEndpoint endpoint = pbvs::ReplayEndpoint(
      {kName, 0, EstimatorGateOptions(config), 1.0, /*stream_id=*/1}, input,
      cli.Get("bus-key", ""), &warning);
  if (!warning.empty()) std::cerr << kName << ": warning: " << warning << "\n";
  pbvs::EstimatorBus bus(&node, &endpoint, &log);
  pbvs::ReplayOptions options;
  options.copy_inputs = cli.Has("copy-input");
  const pbvs::ReplaySummary summary = pbvs::ReplayLog(input, output, &bus, options);
  std::cout << kName << ": replayed " << pbvs::DescribeReplay(summary) << "\n"
            << kName << ": " << pbvs::DescribeEstimatorBus(bus) << std::endl;
  return 0;
}


int Live(const pbvs::CommandLine& cli, const pbvs::EstimatorNodeConfig& config,
         const std::string& config_path) {
  const std::string lcm_url = pbvs::ResolveLcmUrl(cli);
  const std::string lcm_name = lcm_url.empty() ? std::string("(LCM default)") : lcm_url;
  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) throw std::runtime_error("cannot open LCM at '" + lcm_name + "'");
  PrintStart(config, config_path,
             "LCM " + lcm_name + ": " + pbvs::kImageFeaturesChannel + " + " +
                 pbvs::kRobotStatusChannel + " -> " + pbvs::kTargetPoseChannel + ", " +
                 pbvs::kTargetModelChannel + ", " + pbvs::kFeaturePredictionChannel);
  pbvs::EstimatorNode node = pbvs::MakeEstimatorNode(config);
  pbvs::RateLimitedLog log(&std::cerr, std::string(kName) + ": ");
  pbvs::BusEndpoint endpoint = pbvs::BusEndpoint::FromEnvironment(
      {kName, static_cast<int>(getpid()), EstimatorGateOptions(config),
       config.bus.health_period_s, 0},
      pbvs::NowUtime());
  std::cerr << kName << ": " << endpoint.Describe() << "\n"
            << pbvs::BusConfigToYaml(config.bus);
  pbvs::EstimatorBus bus(&node, &endpoint, &log);
  pbvs::LiveBus<pbvs::EstimatorBus> live(&lcm, &bus);
  lcm.subscribe(pbvs::kRobotStatusChannel, &pbvs::LiveBus<pbvs::EstimatorBus>::OnMessage, &live);
  lcm.subscribe(pbvs::kImageFeaturesChannel, &pbvs::LiveBus<pbvs::EstimatorBus>::OnMessage, &live);

  int64_t report_utime = pbvs::MonotonicUtime();
  while (!pbvs::ShutdownRequested()) {
    // A signal interrupts the wait; LCM then returns and the loop sees the request.
    if (lcm.handleTimeout(kReceiveTimeoutMs) < 0 && !pbvs::ShutdownRequested()) {
      throw std::runtime_error("LCM receive failed on " + lcm_name);
    }
    live.Publish(bus.OnTick(pbvs::NowUtime()));
    const int64_t now_utime = pbvs::MonotonicUtime();
    if (now_utime - report_utime >= kReportIntervalUtime) {
      std::cerr << kName << ": " << pbvs::DescribeEstimatorBus(bus) << std::endl;
      report_utime = now_utime;
    }
  }
  std::cerr << kName << ": " << pbvs::DescribeEstimatorBus(bus) << "\n"
            << kName << ": stopping" << std::endl;
  return 0;
}

int Run(const pbvs::CommandLine& cli, const std::string& config_path) {
  cli.RequireNoPositional();
  cli.RequireWith({"out", "copy-input", "quiet", "bus-key"}, "replay", "--replay LOG");
  const pbvs::EstimatorNodeConfig config = pbvs::LoadEstimatorNodeConfig(config_path);
  return cli.Has("replay") ? Replay(cli, config, config_path) : Live(cli, config, config_path);
}

}  // namespace

int main(int argc, char** argv) {
  return pbvs::RunProcess(
      {kName, kUsage, {"replay", "out", "bus-key"}, {"copy-input", "quiet"}, "estimator_node.yaml"}, argc, argv, Run);
}
