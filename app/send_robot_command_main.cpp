// pbvs_send_robot_command: publishes a fixed ROBOT_COMMAND at a rate for a while: a hand
// tool to move the arm, and the command source of the robot sim's process test, including
// deliberately malformed commands (--nan, --wrong-count) that a driver must reject.

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <limits>
#include <sstream>
#include <string>
#include <optional>
#include <vector>

#include <unistd.h>

#include "bus/bus_key.h"
#include "bus/message_auth.h"
#include "lcm_bridge/robot_translators.h"
#include "runtime/process.h"
#include "lcm_bridge/channels.h"

namespace {

constexpr const char* kName = "pbvs_send_robot_command";
constexpr const char* kChannel = pbvs::kRobotCommandChannel;

constexpr const char* kUsage = R"(usage: pbvs_send_robot_command --joints "q1,q2,...,qn" [options]

Publishes ROBOT_COMMAND with the given joint angles (rad) and zero velocity feed-forward,
stamped with the publish time, at --rate for --duration, then exits.

options:
  --joints LIST     joint angles in rad, comma separated (required)
  --rate HZ         messages per second (default 30)
  --duration S      seconds to send for (default 1; at least one message is sent)
  --age S           stamp each message S seconds in the past (tests command expiry)
  --nan             bad input: the first joint angle is NaN
  --unsigned        bad input: no MAC even if a bus key is at hand (a rogue publisher)
  --wrong-count     bad input: the last joint is left out (num_joints one short)
  --lcm-url URL     LCM URL (default: $LCM_DEFAULT_URL, else LCM's default)
  --help            this text

Messages are signed with the run's bus key from $PBVS_BUS_KEY_FILE if it is set (a driver
refuses unsigned commands).
)";

// text as a number >= min_value (CommandLine's parser, then the bound).
double ParseDouble(const std::string& flag, const std::string& text, double min_value) {
  const double value = pbvs::ParseNumber(flag, text);
  if (value < min_value) {
    std::ostringstream expected;
    expected << "a number >= " << min_value;
    throw pbvs::CommandLineError("--" + flag + ": expected " + expected.str() + ", received '" +
                                 text + "'");
  }
  return value;
}

std::vector<double> ParseJoints(const std::string& text) {
  std::vector<double> joints;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    joints.push_back(ParseDouble("joints", item, -std::numeric_limits<double>::max()));
  }
  if (joints.empty()) {
    throw pbvs::CommandLineError(
        "--joints: expected a comma-separated list of joint angles "
        "(rad), received '" +
        text + "'");
  }
  return joints;
}

void SleepUntilMonotonic(int64_t deadline_utime) {
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(deadline_utime / 1000000);
  deadline.tv_nsec = static_cast<long>((deadline_utime % 1000000) * 1000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
    if (pbvs::ShutdownRequested()) return;
  }
}

int Run(const pbvs::CommandLine& cli, const std::string& /*config_path*/) {
  if (!cli.Has("joints")) {
    throw pbvs::CommandLineError(
        "--joints: expected a comma-separated list of joint angles "
        "(rad), received nothing");
  }
  std::vector<double> joints = ParseJoints(cli.Get("joints", ""));
  const double rate_hz = ParseDouble("rate", cli.Get("rate", "30"), 1e-3);
  const double duration_s = ParseDouble("duration", cli.Get("duration", "1"), 0.0);
  const double age_s = ParseDouble("age", cli.Get("age", "0"), 0.0);
  const bool nan = cli.Has("nan");
  const bool wrong_count = cli.Has("wrong-count");
  std::string why;
  std::optional<pbvs::BusKey> key = pbvs::LoadBusKeyFromEnvironment(&why);
  if (cli.Has("unsigned")) {
    key.reset();
    why = "--unsigned";
  }
  pbvs::MessageSigner signer(key, std::string(kName) + " pid " + std::to_string(getpid()),
                             pbvs::RandomStreamId());
  if (wrong_count && joints.size() < 2) {
    throw pbvs::CommandLineError(
        "--wrong-count: expected --joints with at least 2 angles, "
        "received " +
        std::to_string(joints.size()));
  }
  if (wrong_count) joints.pop_back();
  if (nan) joints[0] = std::numeric_limits<double>::quiet_NaN();

  const std::string lcm_url = pbvs::ResolveLcmUrl(cli);
  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) throw std::runtime_error("cannot open LCM at '" + lcm_url + "'");

  // Built by hand, not with ToLcm: ToLcm refuses NaN, and sending it is the point of --nan.
  pbvs::robot_command_t message{};
  message.num_joints = static_cast<int32_t>(joints.size());
  message.position = joints;
  message.velocity.assign(joints.size(), 0.0);

  const int64_t period_utime = static_cast<int64_t>(std::llround(1e6 / rate_hz));
  const int64_t count = std::max<int64_t>(1, std::llround(duration_s * rate_hz));
  const int64_t age_utime = static_cast<int64_t>(std::llround(age_s * 1e6));
  const int64_t start_utime = pbvs::MonotonicUtime();
  std::cerr << kName << ": sending " << count << " x " << kChannel << " (" << joints.size()
            << " joints" << (nan ? ", NaN" : "") << (wrong_count ? ", one joint short" : "");
  if (age_s > 0.0) std::cerr << ", aged " << age_s << " s";
  std::cerr << (signer.has_key() ? ", signed" : ", unsigned (" + why + ")");
  std::cerr << ") at " << rate_hz << " Hz" << std::endl;
  int64_t sent = 0;
  for (; sent < count && !pbvs::ShutdownRequested(); ++sent) {
    SleepUntilMonotonic(start_utime + sent * period_utime);
    message.utime = std::max<int64_t>(0, pbvs::NowUtime() - age_utime);
    message.source_utime = message.utime;
    const std::vector<uint8_t> bytes = signer.Encode(kChannel, message);
    if (lcm.publish(kChannel, bytes.data(), static_cast<unsigned>(bytes.size())) != 0) {
      throw std::runtime_error(std::string("publishing ") + kChannel + " failed on '" + lcm_url +
                               "'");
    }
  }
  std::cerr << kName << ": sent " << sent << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pbvs::RunProcess(
      {kName, kUsage, {"joints", "rate", "duration", "age"}, {"nan", "wrong-count", "unsigned"}}, argc, argv, Run);
}
