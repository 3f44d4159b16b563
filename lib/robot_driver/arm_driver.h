#pragma once
// The driver template for a real arm (docs/hardware.md "A robot driver"): the kit's
// DriverContract in front of an arm reached through a transport (robot_driver/
// arm_transport.h) and a protocol (robot_driver/arm_protocol.h), free of LCM. What is the
// arm's own (its protocol, its link) is in those two; what every driver must do (the
// contract, stamps in the bus clock, the status) is here and shared.
//
// Stamps: a reading is stamped with the midpoint of the READ request and its reply, in the
// bus clock (the injected clock, CLOCK_REALTIME live). That assumes the controller samples
// its encoders when it answers and the link is equally fast both ways; the error is then at
// most half the round trip, which the driver measures and reports (RoundTrip()). A
// controller that stamps its own readings in its own clock would need that clock's offset
// estimated instead: replace Poll's stamping, not the rest.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>

#include "robot_driver/arm_transport.h"
#include "robot_driver/driver_bus.h"
#include "robot_driver/driver_contract.h"

namespace pbvs {

struct ArmDriverOptions {
  DriverContractOptions contract;
  double reply_timeout_s = 0.02;   // s a reply may take (> 0)
  int max_missed_replies = 5;      // consecutive missed READ replies before an arm fault (>= 1)
  double velocity_filter_s = 0.01;  // s, low-pass time constant of the velocity estimate (>= 0)

  // Throws std::invalid_argument ("...: expected X, received Y").
  void Validate() const;
};

class ArmDriver : public CommandHandler {
 public:
  using Clock = std::function<int64_t()>;  // the bus clock, us

  // transport must outlive the driver. Reads the arm once (the start position); throws
  // std::runtime_error if the arm does not answer or answers out of protocol.
  ArmDriver(const ArmDriverOptions& options, ArmTransport* transport, Clock clock,
            RateLimitedLog::Sink log = {});

  // Reads the encoders (READ) and returns the ROBOT_STATUS to publish. A missed reply
  // keeps the previous reading (not published again: nullopt); max_missed_replies requests
  // in a row without one is an arm fault. A STATE FAULT reply is an arm fault until a
  // STATE OK. A reply out of protocol throws std::runtime_error: the link is not to this arm.
  std::optional<RobotStatus> Poll();
  // Checks the command timeout now: sends STOP when it expired.
  void CheckTimeout();
  // Stops the arm where it is (at shutdown).
  void StopArm() { Stop(clock_()); }

  CommandResult HandleCommand(const RobotCommand& command, int64_t now_utime) override;
  CommandResult RefuseCommand(CommandRefusal kind, const std::string& reason,
                              int64_t now_utime) override {
    return contract_.RefuseCommand(kind, reason, now_utime);
  }
  void SetCommandSource(const std::string& source) override { contract_.SetCommandSource(source); }
  void SetStandingRefusal(const std::string& reason) override {
    contract_.SetStandingRefusal(reason);
  }
  RobotMode mode() const override { return contract_.mode(); }

  const JointState& last_reading() const { return joints_; }
  double RoundTrip() const { return round_trip_s_; }  // s, the latest READ's
  int64_t late_replies() const { return late_replies_; }
  int num_joints() const { return contract_.num_joints(); }

 private:
  // Sends a request and returns the reply with its id, dropping late replies to earlier
  // requests; nullopt after reply_timeout_s (max_missed_replies in a row: an arm fault).
  std::optional<std::string> Exchange(const std::string& what, const std::string& line,
                                      int64_t id);
  // Exchange for MOVE / STOP and their acknowledgement; a refusal is an arm fault.
  bool Request(const std::string& what, const std::string& line, int64_t id, int64_t now_utime);
  void Stop(int64_t now_utime);

  ArmDriverOptions options_;
  ArmTransport* transport_;
  Clock clock_;
  DriverContract contract_;
  JointState joints_;
  Eigen::VectorXd commanded_;
  double round_trip_s_ = 0.0;
  int missed_ = 0;             // requests in a row without a reply
  int64_t next_id_ = 0;        // of the last request sent
  int64_t late_replies_ = 0;   // replies that came after their request timed out
};

}  // namespace pbvs
