// pbvs_check_robot_log: summarises the ROBOT_STATUS and SIM_ROBOT_TRUTH traffic of an LCM
// log (lcm-logger) and checks it against expectations: message rates, command counters,
// fault flags, the final mode and position. The robot sim's process test uses it; it also
// answers "did the driver behave?" for any recorded run.

#include <cstdint>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "evaluation/bus_log.h"
#include "evaluation/robot_log_checks.h"
#include "runtime/process.h"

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

std::optional<int64_t> Counter(const pbvs::CommandLine& cli, const char* flag) {
  if (!cli.Has(flag)) return std::nullopt;
  return cli.GetInt(flag, 0, 0);
}

std::optional<double> Number(const pbvs::CommandLine& cli, const char* flag) {
  if (!cli.Has(flag)) return std::nullopt;
  return cli.GetDouble(flag, 0.0);
}

int Run(const pbvs::CommandLine& cli) {
  pbvs::RobotLogExpectations expected;
  expected.status_rate_hz = Number(cli, "status-rate");
  expected.truth_rate_hz = Number(cli, "truth-rate");
  expected.rate_tolerance = cli.GetDouble("rate-tolerance", 0.1, 0.0);
  expected.min_received = Counter(cli, "min-received");
  expected.min_rejected = Counter(cli, "min-rejected");
  expected.min_stale = Counter(cli, "min-stale");
  expected.min_unauthenticated = Counter(cli, "min-unauthenticated");
  expected.min_foreign = Counter(cli, "min-foreign");
  if (cli.Has("final-mode")) expected.final_mode = cli.Get("final-mode", "");
  if (cli.Has("final-position")) {
    expected.final_position = pbvs::ParseNumberList("final-position", cli.Get("final-position", ""));
  }
  expected.position_tolerance = cli.GetDouble("position-tolerance", 1e-3, 0.0);
  expected.max_encoder_error_rad = Number(cli, "max-encoder-error");

  // Bounded reading, each message through the bus gate (and its MAC when bus.key is beside
  // the log): evaluation/bus_log.h.
  const pbvs::RobotTraffic traffic = pbvs::SummarizeRobotTraffic(pbvs::ReadBusLog(cli.positional()[0]));
  for (const std::string& refusal : traffic.refusals) std::cerr << kName << ": " << refusal << "\n";
  if (!traffic.reader_problems.empty()) {
    std::cerr << kName << ": damaged log: " << traffic.reader_problems << "\n";
  }
  pbvs::WriteRobotTraffic(traffic, std::cout);
  const std::vector<std::string> failures = pbvs::CheckRobotTraffic(traffic, expected);
  for (const std::string& failure : failures) std::cout << "FAIL " << failure << "\n";
  std::cout << (failures.empty() ? "OK\n" : "FAILED\n");
  return failures.empty() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ToolSpec spec{kName,
                            kUsage,
                            {"status-rate", "truth-rate", "rate-tolerance", "min-received",
                             "min-rejected", "min-stale", "final-mode", "final-position",
                             "min-unauthenticated", "min-foreign", "position-tolerance",
                             "max-encoder-error"},
                            {},
                            1,
                            1,
                            "one log file"};
  return pbvs::RunTool(spec, argc, argv, Run);
}
