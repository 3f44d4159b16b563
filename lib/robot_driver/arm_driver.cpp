#include "robot_driver/arm_driver.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "robot_driver/arm_protocol.h"

namespace pbvs {
namespace {

int TimeoutMs(double seconds) { return std::max(1, static_cast<int>(std::lround(seconds * 1e3))); }

const ArmDriverOptions& Validated(const ArmDriverOptions& options) {
  options.Validate();
  return options;
}

}  // namespace

void ArmDriverOptions::Validate() const {
  contract.Validate();
  auto fail = [](const std::string& key, const std::string& expected, double received) {
    std::ostringstream out;
    out << "ArmDriverOptions." << key << ": expected " << expected << ", received " << received;
    throw std::invalid_argument(out.str());
  };
  if (!(std::isfinite(reply_timeout_s) && reply_timeout_s > 0.0)) {
    fail("reply_timeout_s", "a time > 0 s", reply_timeout_s);
  }
  if (max_missed_replies < 1) fail("max_missed_replies", "a count >= 1", max_missed_replies);
  if (!(std::isfinite(velocity_filter_s) && velocity_filter_s >= 0.0)) {
    fail("velocity_filter_s", "a time constant >= 0 s", velocity_filter_s);
  }
}

ArmDriver::ArmDriver(const ArmDriverOptions& options, ArmTransport* transport, Clock clock,
                     RateLimitedLog::Sink log)
    : options_(Validated(options)),
      transport_(transport),
      clock_(std::move(clock)),
      contract_(options_.contract, std::move(log)) {
  const int n = contract_.num_joints();
  for (int attempt = 0; attempt < options_.max_missed_replies && joints_.position.size() == 0;
       ++attempt) {
    Poll();
  }
  if (joints_.position.size() != n) {
    throw std::runtime_error("the arm on " + transport_->Describe() + " did not answer READ with " +
                             std::to_string(n) + " joint angles in " +
                             std::to_string(options_.max_missed_replies) + " tries");
  }
  commanded_ = joints_.position;  // the start guard holds the arm where it is
}

std::optional<std::string> ArmDriver::Exchange(const std::string& what,
                                               const std::string& line, int64_t id) {
  transport_->WriteLine(line);
  const int64_t deadline = clock_() + static_cast<int64_t>(options_.reply_timeout_s * 1e6);
  for (;;) {
    const int64_t left_us = deadline - clock_();
    const std::optional<std::string> reply =
        left_us > 0 ? transport_->ReadLine(std::max(1, static_cast<int>(left_us / 1000)))
                    : std::nullopt;
    if (!reply) break;
    const int64_t reply_id = ReplyId(*reply);
    if (reply_id >= 0 && reply_id < id) {
      ++late_replies_;  // the answer to a request that timed out: not this one's
      continue;
    }
    missed_ = 0;
    return reply;
  }
  if (++missed_ >= options_.max_missed_replies) {
    contract_.SetArmFault("no reply to " + what + " from " + transport_->Describe() + " within " +
                              std::to_string(TimeoutMs(options_.reply_timeout_s)) + " ms, " +
                              std::to_string(missed_) + " requests in a row",
                          clock_());
  }
  return std::nullopt;
}

std::optional<RobotStatus> ArmDriver::Poll() {
  const int n = contract_.num_joints();
  const int64_t sent = clock_();
  const int64_t id = ++next_id_;
  const std::optional<std::string> reply = Exchange("READ", FormatReadRequest(id), id);
  const int64_t received = clock_();
  if (!reply) return std::nullopt;
  const ArmState state = ParseStateReply(*reply, n);  // out of protocol: throws
  if (state.fault) {
    contract_.SetArmFault(state.fault_reason, received);
    if (joints_.position.size() != n) return std::nullopt;
    return contract_.Status(joints_, commanded_);
  }
  contract_.ClearArmFault(received);
  round_trip_s_ = 1e-6 * static_cast<double>(received - sent);
  // The midpoint: the controller answered (and read its encoders) half-way, give or take
  // half the round trip. Kept strictly increasing for the estimator's interpolation.
  int64_t stamp = sent + (received - sent) / 2;
  if (joints_.position.size() == n && stamp <= joints_.utime) stamp = joints_.utime + 1;
  Eigen::VectorXd velocity = Eigen::VectorXd::Zero(n);
  if (joints_.position.size() == n) {
    const double dt = 1e-6 * static_cast<double>(stamp - joints_.utime);
    const Eigen::VectorXd raw = (state.position - joints_.position) / dt;
    const double alpha = dt / (options_.velocity_filter_s + dt);
    velocity = joints_.velocity + alpha * (raw - joints_.velocity);
  }
  joints_ = {stamp, state.position, velocity};
  return contract_.Status(joints_, commanded_);
}

bool ArmDriver::Request(const std::string& what, const std::string& line, int64_t id,
                        int64_t now_utime) {
  const std::optional<std::string> reply = Exchange(what, line, id);
  if (!reply) return false;
  try {
    ParseAck(*reply);
  } catch (const std::runtime_error& e) {
    contract_.SetArmFault(e.what(), now_utime);
    return false;
  }
  return true;
}

void ArmDriver::Stop(int64_t now_utime) {
  const int64_t id = ++next_id_;
  if (Request("STOP", FormatStopRequest(id), id, now_utime)) commanded_ = joints_.position;
}

CommandResult ArmDriver::HandleCommand(const RobotCommand& command, int64_t now_utime) {
  const CommandResult result = contract_.HandleCommand(command, joints_.position, now_utime);
  if (result.move) {
    const int64_t id = ++next_id_;
    if (Request("MOVE", FormatMoveRequest(id, result.setpoint, result.velocity), id, now_utime)) {
      commanded_ = result.setpoint;
    }
  }
  if (result.stop) Stop(now_utime);
  return result;
}

void ArmDriver::CheckTimeout() {
  const int64_t now = clock_();
  if (contract_.CheckTimeout(now)) Stop(now);
}

}  // namespace pbvs
