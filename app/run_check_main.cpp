// pbvs_run_check: what must hold in a recorded run while the bus is attacked or the loop is
// disturbed (lib/evaluation/run_checks.h), for the fault suite. Each requested check prints
// "ok" or "FAIL" with the figure; exits 1 if any fails.

#include <iomanip>
#include <iostream>
#include <sstream>

#include "evaluation/run_checks.h"
#include "lcm_bridge/bus_types.h"
#include "runtime/process.h"

namespace {

constexpr const char* kUsage =
    R"(usage: pbvs_run_check LOG [checks]

  --still FROM:TO           true joint motion within [FROM, TO] (wall-clock us, the logger's
  --max-motion RAD            receive time) at most RAD (default 0.001)
  --flag NAME --after US    ROBOT_STATUS raises fault flag NAME (second_publisher,
  --within S                  unauthenticated) within S s (default 1) after US
  --servo-safety N          SERVO / CONVERGED only on poses from >= N features made with a
                            converged model version
  --max-holds N             at most N entries into HOLD
  --max-excites-after-servo N  at most N returns to EXCITE after the first SERVO
  --modes                   print every mode change
)";

int64_t ParseInt64(const std::string& flag, const std::string& text) {
  try {
    std::size_t used = 0;
    const long long value = std::stoll(text, &used);
    if (used == text.size()) return value;
  } catch (const std::exception&) {
  }
  throw pbvs::CommandLineError("--" + flag + ": expected an integer, received '" + text + "'");
}

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ProcessSpec spec{"pbvs_run_check",
                               kUsage,
                               {"still", "max-motion", "flag", "after", "within", "servo-safety",
                                "max-holds", "max-excites-after-servo"},
                               {"modes"},
                               ""};
  return pbvs::RunProcess(spec, argc, argv, [](const pbvs::CommandLine& cli, const std::string&) {
    if (cli.positional().size() != 1) {
      throw pbvs::CommandLineError("expected one LOG, received " +
                                   std::to_string(cli.positional().size()) + " arguments");
    }
    const pbvs::BusLog log = pbvs::ReadBusLog(cli.positional()[0]);
    bool ok = true;
    const auto report = [&](bool pass, const std::string& text) {
      std::cout << (pass ? "ok   " : "FAIL ") << text << "\n";
      ok = ok && pass;
    };
    std::cout << std::fixed << std::setprecision(3);
    if (cli.Has("still")) {
      const std::string window = cli.Get("still", "");
      const std::size_t colon = window.find(':');
      if (colon == std::string::npos) {
        throw pbvs::CommandLineError("--still: expected FROM:TO, received '" + window + "'");
      }
      const int64_t from = ParseInt64("still", window.substr(0, colon));
      const int64_t to = ParseInt64("still", window.substr(colon + 1));
      const double limit = cli.GetDouble("max-motion", 0.001);
      const std::optional<double> motion = pbvs::MaxJointMotion(log, from, to);
      std::ostringstream text;
      text << "true joint motion over " << 1e-6 * static_cast<double>(to - from) << " s: ";
      if (motion) {
        text << 1e3 * *motion << " mrad (limit " << 1e3 * limit << ")";
      } else {
        text << "no SIM_ROBOT_TRUTH in the window";
      }
      report(motion && *motion <= limit, text.str());
    }
    if (cli.Has("flag")) {
      const std::string name = cli.Get("flag", "");
      const int flag = name == "second_publisher" ? pbvs::kRobotFaultSecondPublisher
                       : name == "unauthenticated" ? pbvs::kRobotFaultCommandUnauthenticated
                                                   : 0;
      if (flag == 0) {
        throw pbvs::CommandLineError(
            "--flag: expected second_publisher or unauthenticated, received '" + name + "'");
      }
      const int64_t after = ParseInt64("after", cli.Get("after", "0"));
      const double within = cli.GetDouble("within", 1.0);
      const std::optional<int64_t> seen = pbvs::FirstFaultFlag(log, flag, after);
      std::ostringstream text;
      text << "ROBOT_STATUS fault " << name << ": ";
      if (seen) {
        text << "raised " << 1e-6 * static_cast<double>(*seen - after) << " s after the start";
      } else {
        text << "never raised";
      }
      text << " (limit " << within << " s)";
      report(seen && 1e-6 * static_cast<double>(*seen - after) <= within, text.str());
    }
    if (cli.Has("servo-safety")) {
      const int min_features = cli.GetInt("servo-safety", 4, 1);
      const pbvs::ServoSafety safety = pbvs::CheckServoSafety(log, min_features);
      report(safety.ok() && safety.servo_statuses > 0,
             std::to_string(safety.servo_statuses) + " SERVO/CONVERGED statuses: " +
                 std::to_string(safety.on_too_few_features) + " on a pose from fewer than " +
                 std::to_string(min_features) + " features, " +
                 std::to_string(safety.on_unconverged_model) + " on an unconverged model" +
                 (safety.first_violation.empty() ? "" : " (first: " + safety.first_violation + ")"));
    }
    const pbvs::ModeHistory modes = pbvs::DescribeModes(log);
    if (cli.Has("max-holds")) {
      const int limit = cli.GetInt("max-holds", 0, 0);
      report(modes.holds <= limit, "entries into HOLD: " + std::to_string(modes.holds) +
                                       " (limit " + std::to_string(limit) + ")");
    }
    if (cli.Has("max-excites-after-servo")) {
      const int limit = cli.GetInt("max-excites-after-servo", 0, 0);
      report(modes.excites_after_servo <= limit,
             "returns to EXCITE after SERVO: " + std::to_string(modes.excites_after_servo) +
                 " (limit " + std::to_string(limit) + ")");
    }
    if (cli.Has("modes") || !ok) std::cout << "mode changes:\n" << modes.changes;
    return ok ? 0 : 1;
  });
}
