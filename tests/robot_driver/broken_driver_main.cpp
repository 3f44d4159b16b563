// pbvs_broken_driver: the robot sim with exactly one rule of the driver contract broken on
// purpose, so the driver_check test can show pbvs_driver_check failing it by name:
//   --flaw expiry      ignores the command expiry: acts on stale commands, never holds
//   --flaw nan         "sanitises" a NaN angle to the current setpoint and acts on the command
//   --flaw send_stamp  polls its encoders every third status (33 Hz) but stamps every
//                      ROBOT_STATUS with the time it is sent
// A test fixture, never installed or launched by sim/launch.sh.

#include <cmath>
#include <memory>
#include <string>

#include "lcm_bridge/channels.h"
#include "lcm_bridge/robot_translators.h"
#include "sim/robot/robot_sim_process.h"
#include "runtime/process.h"

namespace {

constexpr const char* kName = "pbvs_broken_driver";
constexpr const char* kUsage = R"(usage: pbvs_broken_driver --flaw expiry|nan|send_stamp [options]

The robot sim with one rule of the driver contract broken on purpose (tests only).

options:
  --flaw NAME      expiry, nan or send_stamp (required)
  --config FILE    robot sim config (default: config/robot_sim.yaml)
  --lcm-url URL    LCM URL
  --help           this text
)";

pbvs::RobotSimProcessHooks Hooks(const std::string& flaw) {
  pbvs::RobotSimProcessHooks hooks;
  if (flaw == "expiry") {
    // An expiry longer than any run: old commands are acted on and silence never holds.
    hooks.edit_options = [](pbvs::RobotSimOptions* options) { options->command_expiry_s = 1e6; };
  } else if (flaw == "nan") {
    hooks.on_command = [](pbvs::RobotSimBus&, pbvs::RobotSim& sim, pbvs::BusEndpoint& endpoint,
                          const void* data, std::size_t size, int64_t now_utime) {
      auto admission = endpoint.gate().Admit<pbvs::robot_command_t>(pbvs::kRobotCommandChannel,
                                                                    data, size, now_utime);
      if (!admission) {  // what the gate refuses is still counted, as DriverBus does
        sim.RefuseCommand(pbvs::RefusalOf(admission.refusal), admission.reason, now_utime);
        return;
      }
      pbvs::robot_command_t& message = *admission.message;
      for (std::size_t i = 0; i < message.position.size(); ++i) {
        if (!std::isfinite(message.position[i]) &&
            static_cast<int>(i) < sim.commanded_position().size()) {
          message.position[i] = sim.commanded_position()[static_cast<int>(i)];  // the flaw
        }
      }
      pbvs::RobotCommand command;
      try {
        command = pbvs::FromLcm(message);
      } catch (const std::invalid_argument& e) {  // other malformed commands still refused
        sim.RefuseCommand(pbvs::CommandRefusal::kMalformed, e.what(), now_utime);
        return;
      }
      sim.HandleCommand(command, now_utime);
    };
  } else if (flaw == "send_stamp") {
    auto count = std::make_shared<int64_t>(0);
    auto last = std::make_shared<pbvs::RobotStatus>();
    hooks.status = [count, last](pbvs::RobotSimBus& bus, pbvs::RobotSim& sim, int64_t) {
      if ((*count)++ % 3 == 0) *last = sim.Status(pbvs::NowUtime());  // the poll
      pbvs::RobotStatus status = *last;
      status.joints.utime = pbvs::NowUtime();  // the flaw: the send time, not the read time
      return bus.driver_bus().EncodeStatus(status);
    };
  } else {
    throw pbvs::CommandLineError("--flaw: expected expiry, nan or send_stamp, received '" + flaw +
                                 "'");
  }
  return hooks;
}

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ProcessSpec spec{kName, kUsage, {"flaw"}, {}, "robot_sim.yaml"};
  return pbvs::RunProcess(spec, argc, argv,
                          [](const pbvs::CommandLine& cli, const std::string& config) {
                            return pbvs::RunRobotSimProcess(kName, cli, config,
                                                            Hooks(cli.Get("flaw", "")));
                          });
}
