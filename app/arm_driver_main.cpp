// pbvs_arm_driver: the robot driver template for a real arm. Polls the arm's encoders over
// its link (TCP or serial, robot_driver/arm_transport.h) in its protocol
// (robot_driver/arm_protocol.h), publishes ROBOT_STATUS, and passes ROBOT_COMMAND through the
// driver kit's contract to the arm. Logic in lib/robot_driver/; this file ties it to LCM, the
// clock and the link. Tested against pbvs_arm_emulator with pbvs_driver_check.

#include <unistd.h>

#include <cerrno>
#include <ctime>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <stdexcept>
#include <string>

#include "bus/bus_endpoint.h"
#include "lcm_bridge/channels.h"
#include "runtime/live_bus.h"
#include "robot_driver/arm_driver.h"
#include "robot_driver/arm_driver_config.h"
#include "robot_driver/driver_bus.h"
#include "runtime/process.h"

namespace {

constexpr const char* kName = "pbvs_arm_driver";
constexpr int kMaxMessagesPerPoll = 50;  // a flood cannot starve the encoder polls

constexpr const char* kUsage = R"(usage: pbvs_arm_driver [options]

The robot driver template for a real arm (docs/hardware.md "A robot driver"): reads the
arm's encoders over its link at status_rate_hz and publishes ROBOT_STATUS; passes every
ROBOT_COMMAND through the driver contract (start guard, rejection, expiry into HOLD,
clamping to the limits and the step) and sends what it accepts to the arm. Replace the
protocol layer (lib/robot_driver/arm_protocol.cpp) with your arm's; check the result with
pbvs_driver_check --driver "pbvs_arm_driver ...". Stops the arm and exits on SIGINT.

options:
  --arm SPEC       the link: tcp:HOST:PORT or serial:DEVICE[:BAUD] (default: the config's)
  --config FILE    driver config (default: config/arm_driver.yaml)
  --lcm-url URL    LCM URL (default: $LCM_DEFAULT_URL, else LCM's default)
  --help           this text
)";

class CommandSubscriber {
 public:
  explicit CommandSubscriber(pbvs::DriverBus* bus) : bus_(bus) {}
  void OnMessage(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
    bus_->OnMessage(channel, buffer->data, static_cast<std::size_t>(buffer->data_size),
                    pbvs::NowUtime());
  }

 private:
  pbvs::DriverBus* bus_;
};

void Publish(lcm::LCM* lcm, const pbvs::BusEvent& event) {
  lcm->publish(event.channel, event.data.data(), static_cast<unsigned>(event.data.size()));
}

// The link, retried until connect_timeout_s: the controller may still be starting.
std::unique_ptr<pbvs::ArmTransport> Connect(const std::string& spec, double timeout_s) {
  const int64_t deadline = pbvs::MonotonicUtime() + static_cast<int64_t>(timeout_s * 1e6);
  bool said = false;
  for (;;) {
    try {
      return pbvs::OpenArmTransport(spec);
    } catch (const std::runtime_error& e) {
      if (pbvs::MonotonicUtime() >= deadline || pbvs::ShutdownRequested()) throw;
      if (!said) std::cerr << kName << ": waiting for the arm: " << e.what() << std::endl;
      said = true;
      usleep(50000);
    }
  }
}

int Run(const pbvs::CommandLine& cli, const std::string& config_path) {
  pbvs::ArmDriverConfig config = pbvs::LoadArmDriverConfig(config_path);
  config.arm = cli.Get("arm", config.arm);
  if (config.arm.empty()) {
    throw pbvs::CommandLineError("--arm: expected tcp:HOST:PORT or serial:DEVICE[:BAUD] (the "
                                 "config names none), received none");
  }
  const std::string lcm_url = pbvs::ResolveLcmUrl(cli);
  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) throw std::runtime_error("cannot open LCM at '" + lcm_url + "'");
  auto log_line = [](const std::string& line) { std::cerr << kName << ": " << line << std::endl; };

  const std::unique_ptr<pbvs::ArmTransport> link = Connect(config.arm, config.connect_timeout_s);
  // The start guard's reference: commands stamped before now were meant for someone else.
  config.options.contract.start_utime = pbvs::NowUtime();
  pbvs::ArmDriver driver(config.options, link.get(), [] { return pbvs::NowUtime(); }, log_line);
  pbvs::BusEndpoint endpoint = pbvs::BusEndpoint::FromEnvironment(
      {kName, static_cast<int>(getpid()), pbvs::ForJoints(config.bus.gate, driver.num_joints()),
       config.bus.health_period_s, 0},
      pbvs::NowUtime());
  pbvs::DriverBus bus(&driver, &endpoint, log_line);
  CommandSubscriber subscriber(&bus);
  lcm.subscribe(pbvs::kRobotCommandChannel, &CommandSubscriber::OnMessage, &subscriber);
  std::cerr << kName << ": " << endpoint.Describe() << "\n"
            << kName << ": " << pbvs::DescribeArmDriverConfig(config) << ", link "
            << link->Describe() << ", start " << driver.last_reading().position.transpose()
            << " rad: " << pbvs::kRobotCommandChannel << " -> " << pbvs::kRobotStatusChannel
            << std::endl;
  if (!endpoint.has_key()) {
    std::cerr << kName << ": REFUSING EVERY ROBOT_COMMAND: " << endpoint.gate().no_key_reason()
              << std::endl;
  }

  const int64_t period = static_cast<int64_t>(1e6 / config.status_rate_hz);
  int64_t next_poll = pbvs::MonotonicUtime();
  while (!pbvs::ShutdownRequested()) try {
    // Commands as they come, between polls; the timeout checked every pass.
    const int64_t wait_us = next_poll - pbvs::MonotonicUtime();
    if (wait_us > 0) lcm.handleTimeout(static_cast<int>(std::max<int64_t>(1, wait_us / 1000)));
    pbvs::DrainPending(&lcm, kMaxMessagesPerPoll);
    driver.CheckTimeout();
    if (pbvs::MonotonicUtime() < next_poll) continue;
    next_poll += period;
    if (next_poll < pbvs::MonotonicUtime()) next_poll = pbvs::MonotonicUtime() + period;
    if (const auto status = driver.Poll()) Publish(&lcm, bus.EncodeStatus(*status));
    if (auto health = bus.HealthIfDue(pbvs::NowUtime())) Publish(&lcm, *health);
  } catch (const std::runtime_error& e) {
    // The link failing while we were asked to stop (the controller stopped with us) ends the
    // run as asked; otherwise it is the error the run ends with.
    if (!pbvs::ShutdownRequested()) throw;
  }
  try {
    driver.StopArm();  // leave the arm held where it is
    std::cerr << kName << ": stopping: the arm told to STOP" << std::endl;
  } catch (const std::runtime_error& e) {
    // The controller may have been stopped with us (one process group): say so, exit cleanly.
    std::cerr << kName << ": stopping; could not tell the arm to STOP: " << e.what() << std::endl;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pbvs::RunProcess({kName, kUsage, {"arm"}, {}, "arm_driver.yaml"}, argc, argv, Run);
}
