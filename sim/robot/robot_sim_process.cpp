#include "sim/robot/robot_sim_process.h"

#include <cerrno>
#include <cmath>
#include <ctime>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "lcm_bridge/channels.h"
#include "runtime/live_bus.h"

namespace pbvs {
namespace {

// Messages handled per servo tick at most, so a flood cannot stall the servo.
constexpr int kMaxMessagesPerTick = 100;
// Beyond this lag (us) behind the tick schedule (the machine stalled) the sim resumes from
// now instead of racing through the missed ticks.
constexpr int64_t kMaxLagUtime = 100000;

// Hands LCM's raw ROBOT_COMMAND bytes to the bus adapter (sim/robot/robot_sim_bus.h), which
// checks and counts them before the sim sees them, or to the hook that replaces it.
class CommandSubscriber {
 public:
  CommandSubscriber(RobotSimBus* bus, RobotSim* sim, BusEndpoint* endpoint,
                    const RobotSimProcessHooks* hooks)
      : bus_(bus), sim_(sim), endpoint_(endpoint), hooks_(hooks) {}
  void OnMessage(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
    const auto size = static_cast<std::size_t>(buffer->data_size);
    if (hooks_->on_command) {
      hooks_->on_command(*bus_, *sim_, *endpoint_, buffer->data, size, NowUtime());
    } else {
      bus_->OnMessage(channel, buffer->data, size, NowUtime());
    }
  }

 private:
  RobotSimBus* bus_;
  RobotSim* sim_;
  BusEndpoint* endpoint_;
  const RobotSimProcessHooks* hooks_;
};

void Publish(lcm::LCM* lcm, const BusEvent& event) {
  lcm->publish(event.channel, event.data.data(), static_cast<unsigned>(event.data.size()));
}

void SleepUntilMonotonic(double deadline_utime) {
  const int64_t deadline_ns = static_cast<int64_t>(deadline_utime * 1000.0);
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(deadline_ns / 1000000000);
  deadline.tv_nsec = static_cast<long>(deadline_ns % 1000000000);
  // A signal interrupts the sleep with EINTR; the caller then sees the shutdown request.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
    if (ShutdownRequested()) return;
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

}  // namespace

int RunRobotSimProcess(const std::string& name, const CommandLine& cli,
                       const std::string& config_path, const RobotSimProcessHooks& hooks) {
  RobotSimConfig config = LoadRobotSimConfig(config_path);
  if (hooks.edit_options) hooks.edit_options(&config.options);
  const std::string lcm_url = ResolveLcmUrl(cli);
  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) {
    throw std::runtime_error("cannot open LCM at '" +
                             (lcm_url.empty() ? std::string("(LCM default)") : lcm_url) + "'");
  }
  auto log_line = [name](const std::string& line) {
    std::cerr << name << ": " << line << std::endl;
  };
  // The start guard's reference: commands stamped before now were meant for someone else.
  RobotSim sim(config.options, log_line, NowUtime());
  BusEndpoint endpoint = BusEndpoint::FromEnvironment(
      {name, static_cast<int>(getpid()), ForJoints(config.bus.gate, sim.num_joints()),
       config.bus.health_period_s, 0},
      NowUtime());
  RobotSimBus bus(&sim, &endpoint, log_line);
  CommandSubscriber subscriber(&bus, &sim, &endpoint, &hooks);
  lcm.subscribe(kRobotCommandChannel, &CommandSubscriber::OnMessage, &subscriber);
  std::cerr << name << ": " << endpoint.Describe() << "\n" << BusConfigToYaml(config.bus);
  if (!endpoint.has_key()) {
    std::cerr << name << ": REFUSING EVERY ROBOT_COMMAND: " << endpoint.gate().no_key_reason()
              << " (reported on ROBOT_STATUS.last_refusal)" << std::endl;
  }

  std::cerr << name << ": " << DescribeRobotSimConfig(config) << ", LCM "
            << (lcm_url.empty() ? std::string("(LCM default)") : lcm_url) << ": "
            << kRobotCommandChannel << " -> " << kRobotStatusChannel << ", "
            << kSimRobotTruthChannel << std::endl;

  const double servo_rate_hz = config.options.servo_rate_hz;
  const double tick_s = 1.0 / servo_rate_hz;
  const double tick_utime = 1e6 / servo_rate_hz;
  double deadline_utime = static_cast<double>(MonotonicUtime());
  for (int64_t k = 0; !ShutdownRequested(); ++k) {
    SleepUntilMonotonic(deadline_utime);
    if (ShutdownRequested()) break;
    DrainPending(&lcm, kMaxMessagesPerTick);
    sim.Step(tick_s, NowUtime());

    const bool status_due = DueOnTick(k, config.status_rate_hz, servo_rate_hz);
    const bool truth_due = DueOnTick(k, config.truth_rate_hz, servo_rate_hz);
    if (status_due || truth_due) {
      // The encoder read time; status and truth due on the same tick share it, so the two
      // can be compared sample by sample.
      const int64_t read_utime = NowUtime();
      if (status_due) {
        Publish(&lcm, hooks.status ? hooks.status(bus, sim, read_utime) : bus.Status(read_utime));
      }
      if (truth_due) Publish(&lcm, bus.Truth(read_utime));
    }
    if (auto health = bus.HealthIfDue(NowUtime())) Publish(&lcm, *health);

    deadline_utime += tick_utime;
    const double lag_utime = static_cast<double>(MonotonicUtime()) - deadline_utime;
    if (lag_utime > kMaxLagUtime) {
      std::cerr << name << ": fell " << lag_utime * 1e-3
                << " ms behind the servo schedule; resuming from now (sim time slips)" << std::endl;
      deadline_utime = static_cast<double>(MonotonicUtime());
    }
  }
  const RobotStatus last = sim.Status(NowUtime());
  std::cerr << name << ": stopping; commands received " << last.commands_received
            << ", rejected " << last.commands_rejected << ", clamped " << last.commands_clamped
            << ", stale " << last.commands_stale << ", unauthenticated "
            << last.commands_unauthenticated << ", from a second controller "
            << last.commands_foreign << std::endl;
  return 0;
}

}  // namespace pbvs
