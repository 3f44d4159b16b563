// pbvs_controller: the PBVS controller on the bus (lib/control/pbvs_controller.h holds the
// logic). Subscribes TARGET_POSE, TARGET_MODEL and ROBOT_STATUS; publishes ROBOT_COMMAND
// (on every pose while servoing, at command_rate_hz while exciting or holding) and
// PBVS_STATUS (on every pose and at least at status_rate_hz).

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <stdexcept>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include <unistd.h>

#include <vector>

#include "bus/bus_endpoint.h"
#include "bus/log_replay.h"
#include "lcm_bridge/channels.h"
#include "control/controller_bus.h"
#include "control/controller_config.h"
#include "control/pbvs_controller.h"
#include "runtime/live_bus.h"
#include "runtime/process.h"
#include "runtime/rate_limited_log.h"

namespace {

constexpr const char* kName = "pbvs_controller";
// Messages handled before a tick at most, so a flood cannot hold the tick back.
constexpr int kMaxMessagesPerTick = 100;
constexpr const char* kUsage = R"(usage: pbvs_controller [--config FILE] [--lcm-url URL]
       pbvs_controller --replay LOG --out OUTLOG [--config FILE] [--bus-key FILE] [--copy-input] [--quiet]

Position-based visual servoing of the arm towards the target (default config
config/controller.yaml). Waits for ROBOT_STATUS and a TRACKING TARGET_POSE, excites the arm
around the estimated target until TARGET_MODEL has converged, then servos the estimated
X_EO to the desired X_EO* and keeps regulating once within tolerance. Holds whenever the
pose is stale, lost or from too few features, saying why on PBVS_STATUS. Stops cleanly on
SIGINT/SIGTERM.

  subscribes: TARGET_POSE, TARGET_MODEL, ROBOT_STATUS
  publishes:  ROBOT_COMMAND, PBVS_STATUS, PBVS_HEALTH
  LCM URL:    --lcm-url, else $LCM_DEFAULT_URL, else LCM's default
  bus key:    $PBVS_BUS_KEY_FILE (sim/launch.sh creates one per run); without it every
              input is refused, so the controller waits and says why

  --replay LOG     instead of the bus, re-run the ROBOT_STATUS, TARGET_MODEL and TARGET_POSE
                   of a recorded log, as fast as possible, the log's timestamps the clock and
                   ticks at command_rate_hz of log time (the recorded arm does not follow the
                   replayed commands: it shows what this controller decides on those inputs)
  --out OUTLOG     with --replay: the log to write ROBOT_COMMAND / PBVS_STATUS to (required)
  --copy-input     with --replay: also copy the input log's other events to OUTLOG
  --quiet          with --replay: only the summary
  --bus-key FILE   with --replay: the run's bus key (default: bus.key beside LOG if there,
                   else no authentication, with a warning)
)";

// What the controller says at start: its config, X_EC, and whether the goal is reachable
// (if not it stays in WAIT and never commands).
void PrintStart(const pbvs::PbvsController& controller, const pbvs::ControllerConfig& config,
                const std::string& config_path, const std::string& io) {
  std::cerr << kName << ": " << config_path << " (" << io << "):\n"
            << pbvs::ControllerConfigToYaml(config) << kName << ": X_EC "
            << config.camera.X_EC.translation().transpose() << " m; "
            << config.controller.X_EO_desired.translation().norm()
            << " m flange to target at the goal\n";
  if (controller.startup_check().reachable) {
    std::cerr << kName << ": " << controller.startup_check().message
              << "; waiting for ROBOT_STATUS and a TRACKING TARGET_POSE\n";
  } else {
    std::cerr << kName << ": REFUSING TO SERVO: " << controller.startup_check().message
              << " (fix desired.X_EO in " << config_path << "); staying in WAIT, no commands\n";
  }
}

int64_t PeriodUtime(double rate_hz) { return static_cast<int64_t>(1e6 / rate_hz); }

int Replay(const pbvs::CommandLine& cli, const pbvs::ControllerConfig& config,
           const std::string& config_path) {
  if (!cli.Has("out")) throw pbvs::CommandLineError("--replay needs --out OUTLOG");
  const std::string input = cli.Get("replay", "");
  const std::string output = cli.Get("out", "");
  const bool quiet = cli.Has("quiet");
  pbvs::PbvsController controller(config.robot.arm, config.camera.X_EC,
                                  config.robot.home_position, config.controller);
  if (!quiet) PrintStart(controller, config, config_path, "replaying " + input + " -> " + output);
  std::string warning;
  pbvs::BusEndpoint endpoint = pbvs::ReplayEndpoint(
      {kName, 0, pbvs::ForJoints(config.bus.gate, controller.arm().num_joints()), 1.0,
       /*stream_id=*/1},
      input, cli.Get("bus-key", ""), &warning);
  if (!warning.empty()) std::cerr << kName << ": warning: " << warning << "\n";
  pbvs::RateLimitedLog log(quiet ? nullptr : &std::cerr, std::string(kName) + ": ", 1000000);
  pbvs::ControllerBus bus(&controller, &endpoint, &log, PeriodUtime(config.status_rate_hz));
  pbvs::ReplayOptions options;
  options.copy_inputs = cli.Has("copy-input");
  options.tick_period_utime = PeriodUtime(config.command_rate_hz);
  const pbvs::ReplaySummary summary = pbvs::ReplayLog(input, output, &bus, options);
  std::cout << kName << ": replayed " << pbvs::DescribeReplay(summary) << "\n"
            << kName << ": ended in mode " << pbvs::ToString(controller.mode()) << std::endl;
  return 0;
}

int Live(const pbvs::CommandLine& cli, const pbvs::ControllerConfig& config,
         const std::string& config_path) {
  const std::string url = pbvs::ResolveLcmUrl(cli);
  lcm::LCM lcm(url);
  if (!lcm.good()) throw std::runtime_error("cannot open LCM (url '" + url + "')");
  pbvs::PbvsController controller(config.robot.arm, config.camera.X_EC,
                                  config.robot.home_position, config.controller);
  PrintStart(controller, config, config_path, "LCM url '" + url + "'");
  pbvs::BusEndpoint endpoint = pbvs::BusEndpoint::FromEnvironment(
      {kName, static_cast<int>(getpid()),
       pbvs::ForJoints(config.bus.gate, controller.arm().num_joints()),
       config.bus.health_period_s, 0},
      pbvs::NowUtime());
  std::cerr << kName << ": " << endpoint.Describe() << "\n" << pbvs::BusConfigToYaml(config.bus);
  pbvs::RateLimitedLog log(&std::cerr, std::string(kName) + ": ", 1000000);
  pbvs::ControllerBus bus(&controller, &endpoint, &log, PeriodUtime(config.status_rate_hz));
  pbvs::LiveBus<pbvs::ControllerBus> live(&lcm, &bus);
  for (const char* channel : {pbvs::kRobotStatusChannel, pbvs::kTargetModelChannel,
                              pbvs::kTargetPoseChannel}) {
    lcm.subscribe(channel, &pbvs::LiveBus<pbvs::ControllerBus>::OnMessage, &live);
  }

  const int64_t tick_utime = PeriodUtime(config.command_rate_hz);
  int64_t next_tick = pbvs::MonotonicUtime();
  while (!pbvs::ShutdownRequested()) {
    const int64_t wait = next_tick - pbvs::MonotonicUtime();
    if (wait > 0) {
      // Returns early on each message. A negative result is an LCM error, or a signal
      // interrupting the wait (then ShutdownRequested() ends the loop).
      if (lcm.handleTimeout(std::max<int>(1, static_cast<int>(wait / 1000))) < 0 &&
          !pbvs::ShutdownRequested()) {
        throw std::runtime_error("LCM receive failed (url '" + url + "')");
      }
      continue;
    }
    next_tick += tick_utime;
    // Do not try to catch up after a stall: one tick, then the regular rate again.
    if (pbvs::MonotonicUtime() - next_tick > tick_utime) {
      next_tick = pbvs::MonotonicUtime() + tick_utime;
    }
    // Whatever arrived while this process was not running is handled before the tick judges
    // the inputs' age: a pose that is waiting in the socket is not stale.
    pbvs::DrainPending(&lcm, kMaxMessagesPerTick);
    live.Publish(bus.OnTick(pbvs::NowUtime()));
  }
  std::cerr << kName << ": stopped in mode " << pbvs::ToString(controller.mode()) << "\n";
  return 0;
}

int Run(const pbvs::CommandLine& cli, const std::string& config_path) {
  cli.RequireNoPositional();
  cli.RequireWith({"out", "copy-input", "quiet", "bus-key"}, "replay", "--replay LOG");
  const pbvs::ControllerConfig config = pbvs::LoadControllerConfig(config_path);
  return cli.Has("replay") ? Replay(cli, config, config_path) : Live(cli, config, config_path);
}

}  // namespace

int main(int argc, char** argv) {
  return pbvs::RunProcess({kName, kUsage, {"replay", "out", "bus-key"}, {"copy-input", "quiet"},
                           "controller.yaml"},
                          argc, argv, Run);
}
