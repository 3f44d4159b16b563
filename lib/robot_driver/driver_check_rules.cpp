#include "robot_driver/driver_check_rules.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include <cstdint>
#include <optional>
#include <set>
#include <tuple>

namespace pbvs {
namespace {

constexpr double kStillRad = 1e-3;     // rad an idle joint may seem to move (encoder noise)
constexpr double kReachedRad = 0.01;   // rad from the target that counts as reached
constexpr double kMinSpeed = 0.1;      // rad/s: slower samples carry no stamp information
constexpr size_t kMinMovingSamples = 8;  // for a stamp-error percentile worth the name
constexpr double kSpeedTolerance = 1.05;  // measured speed may exceed max_velocity by 5 %

double Seconds(int64_t utime) { return 1e-6 * static_cast<double>(utime); }

std::string Ms(double seconds) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << seconds * 1e3 << " ms";
  return out.str();
}

std::string Num(double value, int precision = 3) {
  std::ostringstream out;
  out << std::setprecision(precision) << value;
  return out.str();
}

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const size_t k = static_cast<size_t>(std::ceil(p * static_cast<double>(values.size()))) - 1;
  return values[std::min(k, values.size() - 1)];
}

int64_t PhaseStart(const DriverTrace& trace, CheckPhase phase) {
  for (const auto& [p, utime] : trace.phase_starts) {
    if (p == phase) return utime;
  }
  return 0;
}

// Statuses received during the phases [first, last].
std::vector<const StatusSample*> During(const DriverTrace& trace, CheckPhase first,
                                        CheckPhase last) {
  std::vector<const StatusSample*> out;
  for (const StatusSample& s : trace.statuses) {
    if (s.phase >= first && s.phase <= last) out.push_back(&s);
  }
  return out;
}

const StatusSample* LastBefore(const DriverTrace& trace, int64_t utime) {
  const StatusSample* last = nullptr;
  for (const StatusSample& s : trace.statuses) {
    if (s.receipt_utime <= utime) last = &s;
  }
  return last;
}

// Why a rule could not be judged: the driver ended before (or during) its phase.
std::string ExitedBefore(const DriverTrace& trace, CheckPhase phase) {
  if (!trace.exited || trace.exit_phase > phase) return "";
  return std::string("the driver ended (") + trace.exit_status + ") in phase " +
         ToString(trace.exit_phase) + ", before this rule's phase ended";
}

// Timing of the first HOLDING status after since_utime (receipt), relative to ref_utime.
std::optional<double> HoldingAfter(const DriverTrace& trace, int64_t since_utime,
                                   int64_t until_utime, int64_t ref_utime) {
  for (const StatusSample& s : trace.statuses) {
    if (s.receipt_utime < since_utime || s.receipt_utime > until_utime) continue;
    if (s.status.mode == RobotMode::kHolding) return Seconds(s.receipt_utime - ref_utime);
  }
  return std::nullopt;
}

int64_t LastSend(const DriverTrace& trace, CheckPhase phase) {
  int64_t last = 0;
  for (const SentCommand& c : trace.commands) {
    if (c.phase == phase) last = c.send_utime;
  }
  return last;
}

const SentCommand* FirstSent(const DriverTrace& trace, CheckPhase phase) {
  for (const SentCommand& c : trace.commands) {
    if (c.phase == phase) return &c;
  }
  return nullptr;
}

// Counter deltas across a phase: the last status before it started and the last one before
// the next phase started (its late replies included).
struct Delta {
  bool known = false;
  int64_t received = 0, rejected = 0, stale = 0, clamped = 0;
};
Delta CountersAcross(const DriverTrace& trace, CheckPhase phase) {
  const int64_t start = PhaseStart(trace, phase);
  const int64_t end = PhaseStart(trace, static_cast<CheckPhase>(static_cast<int>(phase) + 1));
  const StatusSample* before = LastBefore(trace, start);
  const StatusSample* after = LastBefore(trace, end > 0 ? end : INT64_MAX);
  Delta d;
  if (before == nullptr || after == nullptr || start == 0) return d;
  d.known = true;
  d.received = after->status.commands_received - before->status.commands_received;
  d.rejected = after->status.commands_rejected - before->status.commands_rejected;
  d.stale = after->status.commands_stale - before->status.commands_stale;
  d.clamped = after->status.commands_clamped - before->status.commands_clamped;
  return d;
}

// Whether any status in [first, last] reports the command of utime accepted.
bool Accepted(const DriverTrace& trace, int64_t command_utime, CheckPhase first, CheckPhase last) {
  for (const StatusSample* s : During(trace, first, last)) {
    if (s->status.last_command_utime == command_utime) return true;
  }
  return false;
}

RuleResult Rule(const std::string& rule, bool pass, const std::string& figure) {
  return {rule, pass, figure};
}

}  // namespace

std::vector<double> StampErrorsInMotion(const std::vector<double>& t_s,
                                        const std::vector<double>& q_rad, double min_speed) {
  std::vector<double> errors;
  const int n = static_cast<int>(std::min(t_s.size(), q_rad.size()));
  for (int i = 2; i + 2 < n; ++i) {
    // Quadratic through the four neighbours (least squares), in time relative to sample i.
    Eigen::Matrix<double, 4, 3> A;
    Eigen::Vector4d b;
    int row = 0;
    for (int k : {i - 2, i - 1, i + 1, i + 2}) {
      const double dt = t_s[k] - t_s[i];
      A.row(row) << 1.0, dt, dt * dt;
      b[row] = q_rad[k];
      ++row;
    }
    const Eigen::Vector3d c = A.colPivHouseholderQr().solve(b);
    const double speed = std::abs(c[1]);
    if (!(speed >= min_speed)) continue;
    errors.push_back(std::abs(q_rad[i] - c[0]) / speed);
  }
  return errors;
}

std::vector<RuleResult> JudgeDriver(const DriverTrace& trace, const DriverCheckOptions& options) {
  std::vector<RuleResult> results;
  const int n = static_cast<int>(options.joints.size());
  const int j = options.joint;
  const double expiry = options.command_expiry_s;

  // 1. It speaks at all.
  if (trace.statuses.empty()) {
    results.push_back(Rule("ROBOT_STATUS within " + Num(options.startup_timeout_s) +
                               " s of the launch",
                           false,
                           trace.exited ? "none; the driver ended (" + trace.exit_status + ")"
                                        : "none received" +
                                              (trace.status_refusals.empty()
                                                   ? std::string()
                                                   : "; refused: " + trace.status_refusals[0])));
    return results;
  }
  const StatusSample& first = trace.statuses.front();
  results.push_back(Rule("ROBOT_STATUS within " + Num(options.startup_timeout_s) + " s of the launch",
                         true,
                         "first after " + Num(Seconds(first.receipt_utime - trace.launch_utime)) +
                             " s"));
  const int reported = static_cast<int>(first.status.joints.position.size());
  results.push_back(Rule("joint count is the robot config's", reported == n,
                         std::to_string(reported) + " joints, expected " + std::to_string(n)));
  if (reported != n) return results;

  // 2. Every status authentic and well-formed.
  results.push_back(Rule(
      "every ROBOT_STATUS signed and well-formed", trace.status_refusals.empty(),
      std::to_string(trace.statuses.size()) + " admitted, " +
          std::to_string(trace.status_refusals.size()) + " refused" +
          (trace.status_refusals.empty() ? "" : " (" + trace.status_refusals[0] + ")")));

  // 3. Rates, until SIGINT.
  const int64_t end_utime = trace.sigint_utime > 0 ? trace.sigint_utime
                            : trace.exited         ? trace.exit_utime
                                                   : trace.statuses.back().receipt_utime;
  std::vector<int64_t> receipts;
  for (const StatusSample& s : trace.statuses) {
    if (s.receipt_utime <= end_utime) receipts.push_back(s.receipt_utime);
  }
  double max_gap = 0.0;
  for (size_t k = 1; k < receipts.size(); ++k) {
    max_gap = std::max(max_gap, Seconds(receipts[k] - receipts[k - 1]));
  }
  const double span = Seconds(receipts.back() - receipts.front());
  const double rate = span > 0.0 ? static_cast<double>(receipts.size() - 1) / span : 0.0;
  // A gap of several periods starves the estimator's interpolation of the encoders.
  const double max_allowed_gap = std::max(4.0 / options.min_status_rate_hz, 0.1);
  results.push_back(Rule("ROBOT_STATUS at >= " + Num(options.min_status_rate_hz) +
                             " Hz, no gap > " + Ms(max_allowed_gap),
                         rate >= options.min_status_rate_hz && max_gap <= max_allowed_gap,
                         Num(rate, 4) + " Hz over " + Num(span) + " s, longest gap " +
                             Ms(max_gap)));
  {
    double health_gap = 0.0;
    std::vector<int64_t> h;
    for (int64_t t : trace.health_utimes) {
      if (t <= end_utime) h.push_back(t);
    }
    if (!h.empty()) {
      health_gap = std::max(Seconds(h.front() - first.receipt_utime), Seconds(end_utime - h.back()));
      for (size_t k = 1; k < h.size(); ++k) health_gap = std::max(health_gap, Seconds(h[k] - h[k - 1]));
    }
    const double allowed = 2.0 * options.health_period_s + 0.5;
    results.push_back(Rule("PBVS_HEALTH at least every " + Num(allowed) + " s", !h.empty() &&
                               health_gap <= allowed,
                           std::to_string(h.size()) + " received, longest gap " +
                               Num(health_gap) + " s"));
  }

  // 4. Encoder stamps.
  int non_increasing = 0;
  std::vector<double> ages;
  for (size_t k = 0; k < trace.statuses.size(); ++k) {
    const StatusSample& s = trace.statuses[k];
    ages.push_back(Seconds(s.receipt_utime - s.status.joints.utime));
    if (k > 0 && s.status.joints.utime <= trace.statuses[k - 1].status.joints.utime) {
      ++non_increasing;
    }
  }
  results.push_back(Rule("encoder stamps strictly increasing", non_increasing == 0,
                         std::to_string(non_increasing) + " of " +
                             std::to_string(trace.statuses.size() - 1) + " steps not increasing"));
  const double min_age = *std::min_element(ages.begin(), ages.end());
  const double max_age = *std::max_element(ages.begin(), ages.end());
  // Negative: stamped in the future of the check's clock (another clock, or a send-time
  // guess ahead of the read); the same host shares CLOCK_REALTIME, so 1 ms is slack enough.
  results.push_back(Rule("encoder stamps in the bus clock (0 <= receipt - utime <= " +
                             Ms(options.max_stamp_age_s) + ")",
                         min_age >= -0.001 && max_age <= options.max_stamp_age_s,
                         "receipt - utime " + Ms(min_age) + " .. " + Ms(max_age) + ", median " +
                             Ms(Percentile(ages, 0.5))));
  {
    std::vector<double> t, q;
    for (const StatusSample* s : During(trace, CheckPhase::kMove, CheckPhase::kMove)) {
      t.push_back(Seconds(s->status.joints.utime - trace.launch_utime));
      q.push_back(s->status.joints.position[j]);
    }
    const std::vector<double> errors = StampErrorsInMotion(t, q, kMinSpeed);
    const std::string why = ExitedBefore(trace, CheckPhase::kMove);
    if (!why.empty() || errors.size() < kMinMovingSamples) {
      results.push_back(Rule("encoder stamps are read times (error p90 <= " +
                                 Ms(options.max_stamp_error_s) + " in motion)",
                             false,
                             !why.empty() ? why
                                          : std::to_string(errors.size()) +
                                                " samples in motion, too few to judge"));
    } else {
      const double p90 = Percentile(errors, 0.9);
      results.push_back(Rule("encoder stamps are read times (error p90 <= " +
                                 Ms(options.max_stamp_error_s) + " in motion)",
                             p90 <= options.max_stamp_error_s,
                             "p90 " + Ms(p90) + ", max " + Ms(Percentile(errors, 1.0)) + " over " +
                                 std::to_string(errors.size()) +
                                 " samples (a constant offset cannot be seen)"));
    }
    // The fastest the joint moved between two statuses, against its limit.
    double top = 0.0;
    for (size_t k = 1; k < t.size(); ++k) {
      if (t[k] > t[k - 1]) top = std::max(top, std::abs(q[k] - q[k - 1]) / (t[k] - t[k - 1]));
    }
    if (why.empty() && !t.empty()) {
      const double limit = options.joints[static_cast<size_t>(j)].max_velocity;
      results.push_back(Rule("joint speed within max_velocity (" + Num(limit) + " rad/s)",
                             top <= kSpeedTolerance * limit,
                             "fastest " + Num(top) + " rad/s between two statuses"));
    }
  }

  // 5. Start guard: IDLE and still until the first valid command; the pre-start command
  // not acted on.
  {
    const std::vector<const StatusSample*> quiet =
        During(trace, CheckPhase::kIdle, CheckPhase::kStartGuard);
    bool idle = !quiet.empty();
    double moved = 0.0;
    for (const StatusSample* s : quiet) {
      idle = idle && s->status.mode == RobotMode::kIdle && s->status.last_command_utime == 0;
      moved = std::max(moved,
                       (s->status.joints.position - trace.start_position).cwiseAbs().maxCoeff());
    }
    const SentCommand* guard = FirstSent(trace, CheckPhase::kStartGuard);
    const Delta d = CountersAcross(trace, CheckPhase::kStartGuard);
    const std::string why = ExitedBefore(trace, CheckPhase::kStartGuard);
    const bool counted = d.known && d.received >= 1;
    std::string figure;
    if (!why.empty()) {
      figure = why;
    } else {
      figure = std::string(idle ? "IDLE" : "not IDLE") + " for " +
               Num(Seconds(quiet.back()->receipt_utime - quiet.front()->receipt_utime)) +
               " s, moved " + Num(moved) + " rad; the command stamped " +
               (guard != nullptr ? Num(Seconds(guard->send_utime - guard->message.utime)) : "?") +
               " s before it was sent (at the launch) " +
               (counted ? "was received and not acted on" : "was not counted as received");
    }
    results.push_back(Rule("start guard: IDLE until a valid command; one stamped before the "
                           "start is not acted on",
                           why.empty() && idle && moved <= kStillRad && counted, figure));
  }

  // 6. Malformed commands.
  for (const auto& [phase, expected, what] :
       {std::tuple<CheckPhase, int64_t, const char*>{CheckPhase::kNan, 1, "a NaN angle"},
        std::tuple<CheckPhase, int64_t, const char*>{CheckPhase::kWrongSize, 2,
                                                     "the wrong joint count (n - 1, n + 1)"}}) {
    const Delta d = CountersAcross(trace, phase);
    bool acted = false;
    for (const SentCommand& c : trace.commands) {
      if (c.phase == phase && Accepted(trace, c.message.utime, phase, CheckPhase::kDone)) {
        acted = true;
      }
    }
    const std::string why = ExitedBefore(trace, phase);
    const int64_t want = (phase == CheckPhase::kWrongSize && n == 1) ? 1 : expected;
    results.push_back(Rule(
        std::string("commands with ") + what + " rejected", why.empty() && d.known &&
                                                                 d.rejected >= want && !acted,
        !why.empty() ? why
                     : "commands_rejected +" + std::to_string(d.rejected) + " of " +
                           std::to_string(want) + (acted ? ", and one was ACCEPTED" : ", none accepted")));
  }

  // 7. Tracking fresh commands.
  {
    const std::vector<const StatusSample*> move = During(trace, CheckPhase::kMove, CheckPhase::kMove);
    const std::string why = ExitedBefore(trace, CheckPhase::kMove);
    bool tracking = false;
    double reached_after = -1.0;
    const int64_t start = PhaseStart(trace, CheckPhase::kMove);
    for (const StatusSample* s : move) {
      tracking = tracking || s->status.mode == RobotMode::kTracking;
      if (reached_after < 0.0 &&
          std::abs(s->status.joints.position[j] - trace.move_target[j]) <= kReachedRad) {
        reached_after = Seconds(s->receipt_utime - start);
      }
    }
    const double final_error =
        move.empty() ? 0.0 : std::abs(move.back()->status.joints.position[j] - trace.move_target[j]);
    results.push_back(Rule(
        "tracks fresh commands (TRACKING, target reached)",
        why.empty() && tracking && reached_after >= 0.0,
        !why.empty() ? why
                     : std::string(tracking ? "TRACKING" : "never TRACKING") + ", " +
                           (reached_after >= 0.0 ? "within " + Num(kReachedRad) + " rad after " +
                                                       Num(reached_after) + " s"
                                                 : "target not reached") +
                           ", final error " + Num(final_error) + " rad"));
  }

  // 8. Clamping to the joint limits.
  {
    const Delta d = CountersAcross(trace, CheckPhase::kClamp);
    const std::string why = ExitedBefore(trace, CheckPhase::kClamp);
    bool flag = false, inside = true;
    double worst = -1e9;  // how far beyond a limit any commanded or measured angle went
    for (const StatusSample* s : During(trace, CheckPhase::kClamp, CheckPhase::kBack)) {
      flag = flag || (s->status.fault_flags & kRobotFaultJointLimitClamped) != 0;
      for (int i = 0; i < n; ++i) {
        const DhJoint& joint = options.joints[static_cast<size_t>(i)];
        for (double q : {s->status.commanded_position[i], s->status.joints.position[i]}) {
          const double beyond = std::max(q - joint.max_position, joint.min_position - q);
          worst = std::max(worst, beyond);
          inside = inside && beyond <= 0.0;
        }
      }
    }
    results.push_back(Rule(
        "commands beyond the joint limits clamped (counted, flagged, never beyond)",
        why.empty() && d.known && d.clamped >= 1 && flag && inside,
        !why.empty() ? why
                     : "commands_clamped +" + std::to_string(d.clamped) +
                           (flag ? ", FAULT_JOINT_LIMIT_CLAMPED" : ", no clamp flag") +
                           ", nearest approach to a limit " + Num(-worst) + " rad" +
                           (inside ? "" : " (BEYOND IT)")));
  }

  // 9. Stale commands: never acted on, and the arm holds within the expiry.
  {
    const std::string why = ExitedBefore(trace, CheckPhase::kStale);
    const Delta d = CountersAcross(trace, CheckPhase::kStale);
    // A stale stamp may equal a fresh command's sent stale_age_s earlier: only a stamp no
    // fresh command had tells that a stale one was accepted.
    std::set<int64_t> fresh;
    for (const SentCommand& c : trace.commands) {
      if (c.phase != CheckPhase::kStale) fresh.insert(c.message.utime);
    }
    bool acted = false;
    for (const SentCommand& c : trace.commands) {
      if (c.phase == CheckPhase::kStale && fresh.count(c.message.utime) == 0 &&
          Accepted(trace, c.message.utime, CheckPhase::kStale, CheckPhase::kDone)) {
        acted = true;
      }
    }
    for (const StatusSample* s : During(trace, CheckPhase::kStale, CheckPhase::kStale)) {
      if (std::abs(s->status.commanded_position[j] - trace.stale_target[j]) < 1e-6) acted = true;
    }
    const int64_t last_fresh = LastSend(trace, CheckPhase::kBack);
    const int64_t stale_end = PhaseStart(trace, CheckPhase::kResume);
    const std::optional<double> hold =
        last_fresh > 0 ? HoldingAfter(trace, last_fresh, stale_end > 0 ? stale_end : INT64_MAX,
                                      last_fresh)
                       : std::nullopt;
    const double allowed = expiry + options.hold_allowance_s;
    results.push_back(Rule(
        "stale commands (" + Ms(options.stale_age_s) + " old) not acted on; HOLD within " +
            Ms(allowed) + " of the last fresh one",
        why.empty() && !acted && d.known && d.stale >= 1 && hold && *hold <= allowed,
        !why.empty() ? why
                     : std::string(acted ? "a stale command was ACTED ON" : "none acted on") +
                           ", commands_stale +" + std::to_string(d.stale) + ", " +
                           (hold ? "HOLDING " + Ms(*hold) + " after the last fresh command"
                                 : "never HOLDING")));
  }

  // 10. Silence: HOLD within the expiry.
  {
    const std::string why = ExitedBefore(trace, CheckPhase::kSilence);
    const int64_t last = LastSend(trace, CheckPhase::kResume);
    const int64_t end = PhaseStart(trace, CheckPhase::kSigint);
    bool resumed = false;
    for (const StatusSample* s : During(trace, CheckPhase::kResume, CheckPhase::kResume)) {
      resumed = resumed || s->status.mode == RobotMode::kTracking;
    }
    const std::optional<double> hold =
        last > 0 ? HoldingAfter(trace, last, end > 0 ? end : INT64_MAX, last) : std::nullopt;
    const double allowed = expiry + options.hold_allowance_s;
    results.push_back(Rule(
        "HOLD within " + Ms(allowed) + " when commands stop (expiry " + Ms(expiry) + ")",
        why.empty() && resumed && hold && *hold <= allowed,
        !why.empty() ? why
                     : std::string(resumed ? "" : "never TRACKING again after the stale phase; ") +
                           (hold ? "HOLDING " + Ms(*hold) + " after the last command"
                                 : "never HOLDING")));
  }

  // 11. Clean exit on SIGINT.
  {
    std::string figure;
    bool pass = false;
    if (trace.sigint_utime == 0) {
      figure = trace.exited ? "the driver ended (" + trace.exit_status + ") in phase " +
                                  ToString(trace.exit_phase) + ", before SIGINT"
                            : "SIGINT never sent";
    } else if (!trace.exited) {
      figure = "still running " + Num(options.sigint_timeout_s) + " s after SIGINT (killed)";
    } else {
      const double after = Seconds(trace.exit_utime - trace.sigint_utime);
      pass = trace.exit_clean && after <= options.sigint_timeout_s;
      figure = trace.exit_status + " " + Num(after) + " s after SIGINT";
    }
    results.push_back(Rule("clean exit on SIGINT within " + Num(options.sigint_timeout_s) + " s",
                           pass, figure));
  }
  return results;
}

std::string FormatRules(const std::vector<RuleResult>& results) {
  std::ostringstream out;
  int failed = 0;
  for (const RuleResult& r : results) {
    out << (r.pass ? "PASS  " : "FAIL  ") << r.rule << ": " << r.figure << "\n";
    if (!r.pass) ++failed;
  }
  out << (failed == 0 ? "driver check PASSED: " : "driver check FAILED: ")
      << results.size() - static_cast<size_t>(failed) << " of " << results.size()
      << " rules passed\n";
  return out.str();
}

}  // namespace pbvs
