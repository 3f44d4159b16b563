#include "evaluation/robot_log_checks.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <ostream>
#include <sstream>

#include "lcm_bridge/channels.h"

namespace pbvs {

void MessageStream::Add(int64_t utime) {
  if (count > 0) max_gap_utime = std::max(max_gap_utime, utime - last_utime);
  if (count == 0) first_utime = utime;
  last_utime = utime;
  ++count;
}

double MessageStream::RateHz() const {
  return count > 1 && last_utime > first_utime
             ? static_cast<double>(count - 1) / (static_cast<double>(last_utime - first_utime) * 1e-6)
             : 0.0;
}

const char* RobotModeName(RobotMode mode) {
  switch (mode) {
    case RobotMode::kIdle:
      return "idle";
    case RobotMode::kHolding:
      return "holding";
    case RobotMode::kTracking:
      return "tracking";
    case RobotMode::kFault:
      return "fault";
  }
  return "unknown";
}

RobotTraffic SummarizeRobotTraffic(const BusLog& log) {
  RobotTraffic t;
  for (const RobotStatus& status : log.robot_status) {
    t.status.Add(status.joints.utime);
    t.fault_flags_seen |= status.fault_flags;
    t.last_status = status;
  }
  std::map<int64_t, const Eigen::VectorXd*> truth_by_utime;
  for (const SimRobotTruth& truth : log.robot_truth) {
    t.truth.Add(truth.utime);
    truth_by_utime[truth.utime] = &truth.position;
  }
  for (const RobotStatus& status : log.robot_status) {
    const auto it = truth_by_utime.find(status.joints.utime);
    if (it == truth_by_utime.end() || it->second->size() != status.joints.position.size()) continue;
    t.max_encoder_error_rad = std::max(
        t.max_encoder_error_rad, (status.joints.position - *it->second).cwiseAbs().maxCoeff());
    ++t.encoder_pairs;
  }
  for (const char* channel : {kRobotStatusChannel, kSimRobotTruthChannel}) {
    const auto it = log.channels.find(channel);
    if (it == log.channels.end() || it->second.invalid == 0) continue;
    t.refused += it->second.invalid;
    t.refusals.push_back(std::string(channel) + ": " + std::to_string(it->second.invalid) +
                         " messages refused, the first: " + it->second.first_error);
  }
  t.reader_problems = log.reader_problems;
  return t;
}

std::vector<std::string> CheckRobotTraffic(const RobotTraffic& t,
                                           const RobotLogExpectations& expected) {
  std::vector<std::string> failures;
  const auto expect = [&failures](bool ok, const std::string& what) {
    if (!ok) failures.push_back(what);
  };
  expect(t.refused == 0, std::to_string(t.refused) + " messages failed to decode");
  const auto expect_rate = [&](const char* flag, const std::optional<double>& rate_hz,
                               const MessageStream& stream) {
    if (!rate_hz) return;
    std::ostringstream what;
    what << "--" << flag << ": expected " << *rate_hz << " Hz +- " << expected.rate_tolerance * 100
         << " %, received " << stream.RateHz() << " Hz";
    expect(std::abs(stream.RateHz() - *rate_hz) <= expected.rate_tolerance * *rate_hz, what.str());
  };
  expect_rate("status-rate", expected.status_rate_hz, t.status);
  expect_rate("truth-rate", expected.truth_rate_hz, t.truth);
  const bool wants_status = expected.min_received || expected.min_rejected || expected.min_stale ||
                            expected.min_unauthenticated || expected.min_foreign ||
                            expected.final_mode || expected.final_position;
  expect(t.last_status || !wants_status, "no ROBOT_STATUS in the log to check");
  if (t.last_status) {
    const RobotStatus& last = *t.last_status;
    const auto expect_counter = [&](const char* flag, const std::optional<int64_t>& minimum,
                                    int64_t value, int32_t fault_flag) {
      if (!minimum) return;
      expect(value >= *minimum, std::string("--") + flag + ": expected >= " +
                                    std::to_string(*minimum) + ", received " + std::to_string(value));
      if (fault_flag != 0 && *minimum > 0) {
        expect((t.fault_flags_seen & fault_flag) != 0,
               std::string("--") + flag + ": expected fault flag " + std::to_string(fault_flag) +
                   " in some ROBOT_STATUS, received flags " + std::to_string(t.fault_flags_seen));
      }
    };
    expect_counter("min-received", expected.min_received, last.commands_received, 0);
    expect_counter("min-rejected", expected.min_rejected, last.commands_rejected,
                   kRobotFaultCommandRejected);
    expect_counter("min-stale", expected.min_stale, last.commands_stale, kRobotFaultCommandStale);
    expect_counter("min-unauthenticated", expected.min_unauthenticated,
                   last.commands_unauthenticated, kRobotFaultCommandUnauthenticated);
    expect_counter("min-foreign", expected.min_foreign, last.commands_foreign,
                   kRobotFaultSecondPublisher);
    if (expected.final_mode) {
      expect(*expected.final_mode == RobotModeName(last.mode),
             "--final-mode: expected " + *expected.final_mode + ", received " +
                 RobotModeName(last.mode));
    }
    if (expected.final_position) {
      const std::vector<double>& want = *expected.final_position;
      const Eigen::VectorXd& measured = last.joints.position;
      if (static_cast<int>(want.size()) != measured.size()) {
        expect(false, "--final-position: expected " + std::to_string(want.size()) +
                          " joints, received " + std::to_string(measured.size()));
      } else {
        for (int i = 0; i < measured.size(); ++i) {
          std::ostringstream what;
          what << "--final-position: joint " << i << " expected " << want[i] << " +- "
               << expected.position_tolerance << " rad, received " << measured[i];
          expect(std::abs(measured[i] - want[i]) <= expected.position_tolerance, what.str());
        }
      }
    }
  }
  if (expected.max_encoder_error_rad) {
    std::ostringstream what;
    what << "--max-encoder-error: expected status/truth pairs with error <= "
         << *expected.max_encoder_error_rad << " rad, received " << t.encoder_pairs
         << " pairs, max " << t.max_encoder_error_rad << " rad";
    expect(t.encoder_pairs > 0 && t.max_encoder_error_rad <= *expected.max_encoder_error_rad,
           what.str());
  }
  return failures;
}

void WriteRobotTraffic(const RobotTraffic& t, std::ostream& out) {
  out << "ROBOT_STATUS: " << t.status.count << " messages, " << t.status.RateHz() << " Hz, max gap "
      << t.status.max_gap_utime * 1e-3 << " ms\n"
      << "SIM_ROBOT_TRUTH: " << t.truth.count << " messages, " << t.truth.RateHz()
      << " Hz, max gap " << t.truth.max_gap_utime * 1e-3 << " ms\n";
  if (t.last_status) {
    const RobotStatus& last = *t.last_status;
    out << "final status: mode " << RobotModeName(last.mode) << ", commands received "
        << last.commands_received << ", rejected " << last.commands_rejected << ", clamped "
        << last.commands_clamped << ", stale " << last.commands_stale << ", unauthenticated "
        << last.commands_unauthenticated << ", foreign " << last.commands_foreign
        << ", fault flags seen " << t.fault_flags_seen << ", position [";
    for (int i = 0; i < last.joints.position.size(); ++i) {
      out << (i == 0 ? "" : ", ") << last.joints.position[i];
    }
    out << "] rad\n";
  }
  out << "encoder vs truth at equal utime: " << t.encoder_pairs << " pairs, max error "
      << t.max_encoder_error_rad << " rad\n";
}

}  // namespace pbvs
