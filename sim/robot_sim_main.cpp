// pbvs_robot_sim: the simulated arm and its controller on the bus, in real time. Subscribes
// ROBOT_COMMAND, publishes ROBOT_STATUS and SIM_ROBOT_TRUTH; all behaviour is in
// sim/robot/robot_sim.h, this file only ties it to LCM and the clock.

#include <cerrno>
#include <cmath>
#include <ctime>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "bus/bus_endpoint.h"
#include "lcm_bridge/live_bus.h"
#include "robot/robot_sim.h"
#include "robot/robot_sim_bus.h"
#include "robot/robot_sim_config.h"
#include "runtime/process.h"

namespace {

constexpr const char* kName = "pbvs_robot_sim";
constexpr const char* kCommandChannel = "ROBOT_COMMAND";
constexpr const char* kStatusChannel = "ROBOT_STATUS";
constexpr const char* kTruthChannel = "SIM_ROBOT_TRUTH";

// Messages handled per servo tick at most, so a flood cannot stall the servo.
constexpr int kMaxMessagesPerTick = 100;
// Beyond this lag (us) behind the tick schedule (the machine stalled) the sim resumes from
// now instead of racing through the missed ticks.
constexpr int64_t kMaxLagUtime = 100000;

constexpr const char* kUsage = R"(usage: pbvs_robot_sim [options]

The simulated arm (the robot config's joints) and its controller, in real time: tracks ROBOT_COMMAND joint
setpoints with velocity and acceleration limits and publishes ROBOT_STATUS (encoders) and
SIM_ROBOT_TRUTH (true joint angles). Stops with SIGINT / SIGTERM.

Every ROBOT_COMMAND must be signed with the run's bus key ($PBVS_BUS_KEY_FILE; sim/launch.sh
creates one per run) and come from one controller at a time: without the key the sim refuses
every command and says so on ROBOT_STATUS.last_refusal.

options:
  --config FILE    robot sim config (default: config/robot_sim.yaml)
  --lcm-url URL    LCM URL (default: $LCM_DEFAULT_URL, else LCM's default)
  --help           this text
)";

// Hands LCM's raw ROBOT_COMMAND bytes to the bus adapter (sim/robot/robot_sim_bus.h), which
// checks and counts them before the sim sees them.
class CommandSubscriber {
 public:
  explicit CommandSubscriber(pbvs::RobotSimBus* bus) : bus_(bus) {}
  void OnMessage(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
    bus_->OnMessage(channel, buffer->data, static_cast<std::size_t>(buffer->data_size),
                    pbvs::NowUtime());
  }

 private:
  pbvs::RobotSimBus* bus_;
};

void Publish(lcm::LCM* lcm, const pbvs::BusEvent& event) {
  lcm->publish(event.channel, event.data.data(), static_cast<unsigned>(event.data.size()));
}

void SleepUntilMonotonic(double deadline_utime) {
  const int64_t deadline_ns = static_cast<int64_t>(deadline_utime * 1000.0);
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(deadline_ns / 1000000000);
  deadline.tv_nsec = static_cast<long>(deadline_ns % 1000000000);
  // A signal interrupts the sleep with EINTR; the caller then sees the shutdown request.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
    if (pbvs::ShutdownRequested()) return;
  }
}

// Whether a message at `rate_hz` is due on servo tick k (of servo_rate_hz): once each time
// k * rate / servo_rate passes a whole number, and on tick 0.
bool DueOnTick(int64_t k, double rate_hz, double servo_rate_hz) {
  if (k == 0) return true;
  auto slot = [&](int64_t tick) {
    return std::floor(static_cast<double>(tick) * rate_hz / servo_rate_hz + 1e-9);
  };
  return slot(k) != slot(k - 1);
}

int Run(const pbvs::CommandLine& cli, const std::string& config_path) {
  const pbvs::RobotSimConfig config = pbvs::LoadRobotSimConfig(config_path);
  const std::string lcm_url = pbvs::ResolveLcmUrl(cli);
  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) {
    throw std::runtime_error("cannot open LCM at '" +
                             (lcm_url.empty() ? std::string("(LCM default)") : lcm_url) + "'");
  }
  auto log_line = [](const std::string& line) { std::cerr << kName << ": " << line << std::endl; };
  pbvs::RobotSim sim(config.options, log_line);
  pbvs::BusEndpoint endpoint = pbvs::BusEndpoint::FromEnvironment(
      {kName, static_cast<int>(getpid()), pbvs::ForJoints(config.bus.gate, sim.num_joints()),
       config.bus.health_period_s, 0},
      pbvs::NowUtime());
  pbvs::RobotSimBus bus(&sim, &endpoint, log_line);
  CommandSubscriber subscriber(&bus);
  lcm.subscribe(kCommandChannel, &CommandSubscriber::OnMessage, &subscriber);
  std::cerr << kName << ": " << endpoint.Describe() << "\n" << pbvs::BusConfigToYaml(config.bus);
  if (!endpoint.has_key()) {
    std::cerr << kName << ": REFUSING EVERY ROBOT_COMMAND: " << endpoint.gate().no_key_reason()
              << " (reported on ROBOT_STATUS.last_refusal)" << std::endl;
  }

  std::cerr << kName << ": " << pbvs::DescribeRobotSimConfig(config) << ", LCM "
            << (lcm_url.empty() ? std::string("(LCM default)") : lcm_url) << ": " << kCommandChannel
            << " -> " << kStatusChannel << ", " << kTruthChannel << std::endl;

  const double servo_rate_hz = config.options.servo_rate_hz;
  const double tick_s = 1.0 / servo_rate_hz;
  const double tick_utime = 1e6 / servo_rate_hz;
  double deadline_utime = static_cast<double>(pbvs::MonotonicUtime());
  for (int64_t k = 0; !pbvs::ShutdownRequested(); ++k) {
    SleepUntilMonotonic(deadline_utime);
    if (pbvs::ShutdownRequested()) break;
    pbvs::DrainPending(&lcm, kMaxMessagesPerTick);
    sim.Step(tick_s, pbvs::NowUtime());

    const bool status_due = DueOnTick(k, config.status_rate_hz, servo_rate_hz);
    const bool truth_due = DueOnTick(k, config.truth_rate_hz, servo_rate_hz);
    if (status_due || truth_due) {
      // The encoder read time; status and truth due on the same tick share it, so the two
      // can be compared sample by sample.
      const int64_t read_utime = pbvs::NowUtime();
      if (status_due) Publish(&lcm, bus.Status(read_utime));
      if (truth_due) Publish(&lcm, bus.Truth(read_utime));
    }
    if (auto health = bus.HealthIfDue(pbvs::NowUtime())) Publish(&lcm, *health);

    deadline_utime += tick_utime;
    const double lag_utime = static_cast<double>(pbvs::MonotonicUtime()) - deadline_utime;
    if (lag_utime > kMaxLagUtime) {
      std::cerr << kName << ": fell " << lag_utime * 1e-3
                << " ms behind the servo schedule; resuming from now (sim time slips)" << std::endl;
      deadline_utime = static_cast<double>(pbvs::MonotonicUtime());
    }
  }
  const pbvs::RobotStatus last = sim.Status(pbvs::NowUtime());
  std::cerr << kName << ": stopping; commands received " << last.commands_received << ", rejected "
            << last.commands_rejected << ", clamped " << last.commands_clamped << ", stale "
            << last.commands_stale << ", unauthenticated " << last.commands_unauthenticated
            << ", from a second controller " << last.commands_foreign << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  pbvs::ProcessSpec spec;
  spec.name = kName;
  spec.usage = kUsage;
  spec.default_config = "robot_sim.yaml";
  return pbvs::RunProcess(spec, argc, argv, Run);
}
