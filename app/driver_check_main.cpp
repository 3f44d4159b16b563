// pbvs_driver_check: the conformance test of a robot driver. Starts the driver command,
// runs the script of robot_driver/driver_check_plan.h against it over LCM (commands signed
// with the run's bus key), judges the rules of robot_driver/driver_check_rules.h and prints
// each with PASS / FAIL and its figure. Exit 0 if every rule passed, 1 if one failed.

#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "bus/bus_endpoint.h"
#include "bus/bus_key.h"
#include "lcm_bridge/channels.h"
#include "lcm_bridge/robot_translators.h"
#include "pbvs/process_health_t.hpp"
#include "robot_driver/driver_check_config.h"
#include "robot_driver/driver_check_rules.h"
#include "runtime/child_process.h"
#include "runtime/process.h"

namespace {

constexpr const char* kName = "pbvs_driver_check";

constexpr const char* kUsage = R"(usage: pbvs_driver_check --driver "COMMAND" [options]

The conformance test of a robot driver (docs/hardware.md "pbvs_driver_check"): starts
COMMAND (with /bin/sh, in its own process group), commands it over ROBOT_COMMAND for about
10 s and judges what it reports on ROBOT_STATUS and PBVS_HEALTH: channels and rates, encoder
stamps (increasing, in the bus clock, read times), the start guard, NaN and wrong-size
commands rejected, clamping at the joint limits, HOLD within the expiry on stale commands
and on silence, a clean exit on SIGINT. Prints each rule with PASS / FAIL and its figure.

It MOVES THE ARM: joint `joint` of the config by `move_rad` toward the middle of its range,
and toward its limit for a moment. Run it on a real arm only with the workspace clear.

The driver gets the run's bus key: $PBVS_BUS_KEY_FILE if set, else a fresh one (exported to
the command). Write a compound command with `exec` before the driver ("emulator & exec
driver"): the exit judged is the command's.

options:
  --driver COMMAND   the driver to test (required)
  --config FILE      what the driver is held to (default: config/driver_check.yaml)
  --driver-log FILE  the driver's stdout and stderr (default: a temp file, printed on failure)
  --lcm-url URL      LCM URL (default: $LCM_DEFAULT_URL, else LCM's default)
  --help             this text

Exit status: 0 every rule passed, 1 a rule failed or the check could not run, 2 bad usage.
)";

// Receives ROBOT_STATUS and PBVS_HEALTH for the plan; only the driver's group's health counts.
class Receiver {
 public:
  Receiver(pbvs::DriverCheckPlan* plan, pbvs::BusEndpoint* endpoint, int num_joints)
      : plan_(plan), endpoint_(endpoint), num_joints_(num_joints) {}
  void set_group(pid_t group) { group_ = group; }

  void OnStatus(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
    const int64_t now = pbvs::NowUtime();
    const auto admission = endpoint_->gate().Admit<pbvs::robot_status_t>(
        channel, buffer->data, static_cast<std::size_t>(buffer->data_size), now);
    if (!admission) {
      plan_->OnStatusRefused(admission.reason);
      return;
    }
    try {
      plan_->OnStatus(pbvs::FromLcm(*admission.message), now);
    } catch (const std::invalid_argument& e) {
      plan_->OnStatusRefused(std::string(channel) + ": " + e.what());
    }
  }
  void OnHealth(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
    const int64_t now = pbvs::NowUtime();
    const auto admission = endpoint_->gate().Admit<pbvs::process_health_t>(
        channel, buffer->data, static_cast<std::size_t>(buffer->data_size), now);
    if (admission && InGroup(admission.message->pid)) plan_->OnHealth(now);
  }

 private:
  // Whether pid belongs to the driver's process group (/proc/PID/stat, field 5).
  bool InGroup(int pid) const {
    if (pid <= 0 || group_ <= 0) return false;
    if (pid == group_) return true;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(stat, line)) return false;
    const std::size_t close = line.rfind(')');  // the name may hold spaces
    if (close == std::string::npos) return false;
    std::istringstream rest(line.substr(close + 1));
    std::string state;
    long ppid = 0, pgrp = 0;
    rest >> state >> ppid >> pgrp;
    return pgrp == group_;
  }

  pbvs::DriverCheckPlan* plan_;
  pbvs::BusEndpoint* endpoint_;
  int num_joints_;
  pid_t group_ = -1;
};

// The run's bus key: the caller's, or a fresh one in a temp dir exported to the driver.
std::string EnsureBusKey() {
  if (const char* file = std::getenv("PBVS_BUS_KEY_FILE"); file != nullptr && *file != '\0') {
    return std::string("the bus key of $PBVS_BUS_KEY_FILE (") + file + ")";
  }
  char dir[] = "/tmp/pbvs_driver_check.XXXXXX";
  if (mkdtemp(dir) == nullptr) throw std::runtime_error("cannot create a temp dir for the bus key");
  const std::string path = std::string(dir) + "/bus.key";
  pbvs::CreateBusKeyFile(path);
  setenv("PBVS_BUS_KEY_FILE", path.c_str(), 1);
  return "a fresh bus key (" + path + ")";
}

std::string TempLogPath() {
  char dir[] = "/tmp/pbvs_driver_check_log.XXXXXX";
  if (mkdtemp(dir) == nullptr) throw std::runtime_error("cannot create a temp dir for the log");
  return std::string(dir) + "/driver.log";
}

void PrintTail(const std::string& path, int lines) {
  std::ifstream in(path);
  std::vector<std::string> all;
  for (std::string line; std::getline(in, line);) all.push_back(line);
  const std::size_t from = all.size() > static_cast<std::size_t>(lines) ? all.size() - lines : 0;
  std::cerr << "--- the driver's log (" << path << "), last " << all.size() - from << " lines:\n";
  for (std::size_t k = from; k < all.size(); ++k) std::cerr << all[k] << "\n";
}

int Run(const pbvs::CommandLine& cli, const std::string& config_path) {
  if (!cli.Has("driver") || cli.Get("driver", "").empty()) {
    throw pbvs::CommandLineError("--driver: expected the driver's command, received none");
  }
  const std::string command = cli.Get("driver", "");
  const pbvs::DriverCheckConfig config = pbvs::LoadDriverCheckConfig(config_path);
  const std::string key_line = EnsureBusKey();
  const std::string lcm_url = pbvs::ResolveLcmUrl(cli);
  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) {
    throw std::runtime_error("cannot open LCM at '" +
                             (lcm_url.empty() ? std::string("(LCM default)") : lcm_url) + "'");
  }
  const int n = static_cast<int>(config.options.joints.size());
  pbvs::BusEndpoint endpoint = pbvs::BusEndpoint::FromEnvironment(
      {kName, static_cast<int>(getpid()), pbvs::ForJoints(config.bus.gate, n),
       config.bus.health_period_s, 0},
      pbvs::NowUtime());
  const std::string log_path = cli.Has("driver-log") ? cli.Get("driver-log", "") : TempLogPath();
  std::cerr << kName << ": config " << config.file << " (robot " << config.robot_file << ", " << n
            << " joints), " << key_line << ", LCM "
            << (lcm_url.empty() ? std::string("(LCM default)") : lcm_url) << "\n"
            << kName << ": starting the driver: " << command << " (log " << log_path << ")"
            << std::endl;

  const int64_t launch = pbvs::NowUtime();
  pbvs::DriverCheckPlan plan(config.options, launch);
  Receiver receiver(&plan, &endpoint, n);
  lcm.subscribe(pbvs::kRobotStatusChannel, &Receiver::OnStatus, &receiver);
  lcm.subscribe(pbvs::kHealthChannel, &Receiver::OnHealth, &receiver);
  auto child = std::make_unique<pbvs::ChildProcess>(command, log_path);
  receiver.set_group(child->pid());

  while (!plan.done()) {
    if (pbvs::ShutdownRequested()) {
      std::cerr << kName << ": interrupted; stopping the driver" << std::endl;
      return 1;  // the child's destructor kills its group
    }
    lcm.handleTimeout(1);
    const int64_t now = pbvs::NowUtime();
    if (auto exit = child->Poll()) plan.OnExit(exit->what, exit->clean, now);
    for (const pbvs::robot_command_t& message : plan.Advance(now)) {
      const pbvs::BusEvent event = endpoint.Encode(pbvs::kRobotCommandChannel, message);
      lcm.publish(event.channel, event.data.data(), static_cast<unsigned>(event.data.size()));
    }
    if (plan.sigint_due()) {
      child->SignalGroup(SIGINT);
      plan.OnSigintSent(pbvs::NowUtime());
    }
    const std::string progress = plan.TakeProgress();
    if (!progress.empty()) std::cerr << progress << std::flush;
  }
  child.reset();  // whatever is left of the group is killed
  const std::vector<pbvs::RuleResult> results = pbvs::JudgeDriver(plan.trace(), config.options);
  std::cout << pbvs::FormatRules(results) << std::flush;
  bool pass = true;
  for (const pbvs::RuleResult& r : results) pass = pass && r.pass;
  if (!pass) PrintTail(log_path, 15);
  return pass ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return pbvs::RunProcess(
      {kName, kUsage, {"driver", "driver-log"}, {}, "driver_check.yaml"}, argc, argv, Run);
}
