// pbvs_check_robot_log: summarises the ROBOT_STATUS and SIM_ROBOT_TRUTH traffic of an LCM
// log (lcm-logger) and checks it against expectations: message rates, command counters,
// fault flags, the final mode and position. The robot sim's process test uses it; it also
// answers "did the driver behave?" for any recorded run.

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "evaluation/bus_log.h"
#include "runtime/process.h"
#include "lcm_bridge/channels.h"

namespace {

constexpr const char* kName = "pbvs_check_robot_log";

constexpr const char* kUsage = R"(usage: pbvs_check_robot_log LOG [checks]

Prints a summary of ROBOT_STATUS and SIM_ROBOT_TRUTH in the LCM log LOG; exits 1 if a
check fails, 0 otherwise. Rates are measured from the messages' utime.

checks:
  --status-rate HZ          ROBOT_STATUS rate within --rate-tolerance of HZ
  --truth-rate HZ           SIM_ROBOT_TRUTH rate likewise
  --rate-tolerance F        relative, default 0.1
  --min-received N          final commands_received >= N
  --min-rejected N          final commands_rejected >= N, and FAULT_COMMAND_REJECTED seen
  --min-stale N             final commands_stale >= N, and FAULT_COMMAND_STALE seen
  --min-unauthenticated N   final commands_unauthenticated >= N, and its fault flag seen
  --min-foreign N           final commands_foreign >= N, and FAULT_SECOND_PUBLISHER seen
  --final-mode MODE         idle, holding, tracking or fault
  --final-position LIST     final measured joint angles (rad, comma separated) ...
  --position-tolerance RAD  ... within this, default 1e-3
  --max-encoder-error RAD   |status position - truth position| at equal utime at most RAD
  --help                    this text
)";

struct Stream {
  int64_t count = 0;
  int64_t first_utime = 0;
  int64_t last_utime = 0;
  int64_t max_gap_utime = 0;

  void Add(int64_t utime) {
    if (count > 0) max_gap_utime = std::max(max_gap_utime, utime - last_utime);
    if (count == 0) first_utime = utime;
    last_utime = utime;
    ++count;
  }
  double RateHz() const {
    return count > 1 ? (count - 1) / (static_cast<double>(last_utime - first_utime) * 1e-6) : 0.0;
  }
};

const char* ModeName(pbvs::RobotMode mode) {
  switch (mode) {
    case pbvs::RobotMode::kIdle:
      return "idle";
    case pbvs::RobotMode::kHolding:
      return "holding";
    case pbvs::RobotMode::kTracking:
      return "tracking";
    case pbvs::RobotMode::kFault:
      return "fault";
  }
  return "unknown";
}

int Run(const pbvs::CommandLine& cli, const std::string& /*config_path*/) {
  if (cli.positional().size() != 1) {
    throw pbvs::CommandLineError("expected one LOG file, received " +
                                 std::to_string(cli.positional().size()) + " arguments");
  }
  const std::string log_path = cli.positional()[0];
  // Bounded reading, each message through the bus gate (and its MAC when bus.key is beside
  // the log): evaluation/bus_log.h.
  const pbvs::BusLog log = pbvs::ReadBusLog(log_path);

  Stream status_stream, truth_stream;
  pbvs::RobotStatus last_status;
  int32_t flags_seen = 0;
  std::map<int64_t, Eigen::VectorXd> truth_by_utime;
  const std::vector<pbvs::RobotStatus>& statuses = log.robot_status;
  for (const pbvs::RobotStatus& status : statuses) {
    status_stream.Add(status.joints.utime);
    flags_seen |= status.fault_flags;
    last_status = status;
  }
  for (const pbvs::SimRobotTruth& truth : log.robot_truth) {
    truth_stream.Add(truth.utime);
    truth_by_utime[truth.utime] = truth.position;
  }
  int64_t undecodable = 0;
  for (const char* channel : {pbvs::kRobotStatusChannel, pbvs::kSimRobotTruthChannel}) {
    const auto it = log.channels.find(channel);
    if (it == log.channels.end() || it->second.invalid == 0) continue;
    undecodable += it->second.invalid;
    std::cerr << kName << ": " << channel << ": " << it->second.invalid
              << " messages refused, the first: " << it->second.first_error << "\n";
  }
  if (!log.reader_problems.empty()) {
    std::cerr << kName << ": damaged log: " << log.reader_problems << "\n";
  }

  double max_encoder_error = 0.0;
  int64_t paired = 0;
  for (const pbvs::RobotStatus& status : statuses) {
    const auto it = truth_by_utime.find(status.joints.utime);
    if (it == truth_by_utime.end() || it->second.size() != status.joints.position.size()) {
      continue;
    }
    max_encoder_error =
        std::max(max_encoder_error, (status.joints.position - it->second).cwiseAbs().maxCoeff());
    ++paired;
  }

  std::cout << "ROBOT_STATUS: " << status_stream.count << " messages, " << status_stream.RateHz()
            << " Hz, max gap " << status_stream.max_gap_utime * 1e-3 << " ms\n"
            << "SIM_ROBOT_TRUTH: " << truth_stream.count << " messages, " << truth_stream.RateHz()
            << " Hz, max gap " << truth_stream.max_gap_utime * 1e-3 << " ms\n";
  if (status_stream.count > 0) {
    std::cout << "final status: mode " << ModeName(last_status.mode) << ", commands received "
              << last_status.commands_received << ", rejected " << last_status.commands_rejected
              << ", clamped " << last_status.commands_clamped << ", stale "
              << last_status.commands_stale << ", unauthenticated "
              << last_status.commands_unauthenticated << ", foreign "
              << last_status.commands_foreign << ", fault flags seen " << flags_seen
              << ", position [";
    for (int i = 0; i < last_status.joints.position.size(); ++i) {
      std::cout << (i == 0 ? "" : ", ") << last_status.joints.position[i];
    }
    std::cout << "] rad\n";
  }
  std::cout << "encoder vs truth at equal utime: " << paired << " pairs, max error "
            << max_encoder_error << " rad\n";

  std::vector<std::string> failures;
  auto expect = [&failures](bool ok, const std::string& what) {
    if (!ok) failures.push_back(what);
  };
  expect(undecodable == 0, std::to_string(undecodable) + " messages failed to decode");
  const double tolerance = pbvs::ParseNumber("rate-tolerance", cli.Get("rate-tolerance", "0.1"));
  for (const auto& [flag, stream] :
       {std::pair<const char*, const Stream*>{"status-rate", &status_stream},
        std::pair<const char*, const Stream*>{"truth-rate", &truth_stream}}) {
    if (!cli.Has(flag)) continue;
    const double expected = pbvs::ParseNumber(flag, cli.Get(flag, ""));
    std::ostringstream what;
    what << "--" << flag << ": expected " << expected << " Hz +- " << tolerance * 100
         << " %, received " << stream->RateHz() << " Hz";
    expect(std::abs(stream->RateHz() - expected) <= tolerance * expected, what.str());
  }
  const bool has_status = status_stream.count > 0;
  expect(
      has_status || !(cli.Has("min-received") || cli.Has("min-rejected") || cli.Has("min-stale") ||
                      cli.Has("final-mode") || cli.Has("final-position")),
      "no ROBOT_STATUS in the log to check");
  if (has_status) {
    auto expect_counter = [&](const char* flag, int64_t value, int32_t fault_flag) {
      if (!cli.Has(flag)) return;
      const int minimum = cli.GetInt(flag, 0, 0);
      expect(value >= minimum, std::string("--") + flag + ": expected >= " +
                                   std::to_string(minimum) + ", received " + std::to_string(value));
      if (fault_flag != 0 && minimum > 0) {
        expect((flags_seen & fault_flag) != 0,
               std::string("--") + flag + ": expected fault flag " + std::to_string(fault_flag) +
                   " in some ROBOT_STATUS, received flags " + std::to_string(flags_seen));
      }
    };
    expect_counter("min-received", last_status.commands_received, 0);
    expect_counter("min-rejected", last_status.commands_rejected, pbvs::kRobotFaultCommandRejected);
    expect_counter("min-stale", last_status.commands_stale, pbvs::kRobotFaultCommandStale);
    expect_counter("min-unauthenticated", last_status.commands_unauthenticated,
                   pbvs::kRobotFaultCommandUnauthenticated);
    expect_counter("min-foreign", last_status.commands_foreign, pbvs::kRobotFaultSecondPublisher);
    if (cli.Has("final-mode")) {
      const std::string mode = cli.Get("final-mode", "");
      expect(mode == ModeName(last_status.mode),
             "--final-mode: expected " + mode + ", received " + ModeName(last_status.mode));
    }
    if (cli.Has("final-position")) {
      const std::vector<double> expected =
          pbvs::ParseNumberList("final-position", cli.Get("final-position", ""));
      const double position_tolerance =
          pbvs::ParseNumber("position-tolerance", cli.Get("position-tolerance", "1e-3"));
      const Eigen::VectorXd& measured = last_status.joints.position;
      if (static_cast<int>(expected.size()) != measured.size()) {
        expect(false, "--final-position: expected " + std::to_string(expected.size()) +
                          " joints, received " + std::to_string(measured.size()));
      } else {
        for (int i = 0; i < measured.size(); ++i) {
          std::ostringstream what;
          what << "--final-position: joint " << i << " expected " << expected[i] << " +- "
               << position_tolerance << " rad, received " << measured[i];
          expect(std::abs(measured[i] - expected[i]) <= position_tolerance, what.str());
        }
      }
    }
  }
  if (cli.Has("max-encoder-error")) {
    const double limit = pbvs::ParseNumber("max-encoder-error", cli.Get("max-encoder-error", ""));
    std::ostringstream what;
    what << "--max-encoder-error: expected status/truth pairs with error <= " << limit
         << " rad, received " << paired << " pairs, max " << max_encoder_error << " rad";
    expect(paired > 0 && max_encoder_error <= limit, what.str());
  }

  for (const std::string& failure : failures) std::cout << "FAIL " << failure << "\n";
  std::cout << (failures.empty() ? "OK\n" : "FAILED\n");
  return failures.empty() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ProcessSpec spec{kName,
                               kUsage,
                               {"status-rate", "truth-rate", "rate-tolerance", "min-received",
                                "min-rejected", "min-stale", "final-mode", "final-position",
                                "min-unauthenticated", "min-foreign", "position-tolerance",
                                "max-encoder-error"},
                               {},
                               ""};
  return pbvs::RunProcess(spec, argc, argv, Run);
}
