#include "lcm_bridge/robot_translators.h"

#include <string>
#include <vector>

#include "lcm_bridge/field_checks.h"

namespace pbvs {
namespace {

// The field checks and pose conversions every translator shares (field_checks.h).
using namespace lcm_bridge_internal;  // NOLINT(build/namespaces)

static_assert(static_cast<int>(RobotMode::kIdle) == robot_status_t::MODE_IDLE);
static_assert(static_cast<int>(RobotMode::kHolding) == robot_status_t::MODE_HOLDING);
static_assert(static_cast<int>(RobotMode::kTracking) == robot_status_t::MODE_TRACKING);
static_assert(static_cast<int>(RobotMode::kFault) == robot_status_t::MODE_FAULT);
static_assert(kRobotFaultNone == robot_status_t::FAULT_NONE);
static_assert(kRobotFaultJointLimitClamped == robot_status_t::FAULT_JOINT_LIMIT_CLAMPED);
static_assert(kRobotFaultCommandStale == robot_status_t::FAULT_COMMAND_STALE);
static_assert(kRobotFaultCommandRejected == robot_status_t::FAULT_COMMAND_REJECTED);
static_assert(kRobotFaultCommandUnauthenticated ==
              robot_status_t::FAULT_COMMAND_UNAUTHENTICATED);
static_assert(kRobotFaultSecondPublisher == robot_status_t::FAULT_SECOND_PUBLISHER);

void CheckNumJoints(const std::string& where, int32_t num_joints, int expected_num_joints) {
  CheckNonNegative(where, num_joints);
  if (expected_num_joints != kAnyNumJoints && num_joints != expected_num_joints) {
    ThrowExpected(where, std::to_string(expected_num_joints) + " joints (the robot's)",
                  std::to_string(num_joints));
  }
}

// A joint array of the message: sized by num_joints and finite.
void CheckJointArray(const std::string& where, const std::vector<double>& values,
                     int32_t num_joints) {
  CheckArraySize(where, values.size(), num_joints, "num_joints");
  CheckFiniteArray(where, values.data(), num_joints);
}

Eigen::VectorXd ToEigen(const std::vector<double>& values) {
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

std::vector<double> ToStd(const Eigen::VectorXd& values) {
  return std::vector<double>(values.data(), values.data() + values.size());
}

void CheckStatus(const robot_status_t& message, int expected_num_joints) {
  CheckNonNegative("robot_status_t.utime", message.utime);
  CheckNumJoints("robot_status_t.num_joints", message.num_joints, expected_num_joints);
  CheckJointArray("robot_status_t.position", message.position, message.num_joints);
  CheckJointArray("robot_status_t.velocity", message.velocity, message.num_joints);
  CheckJointArray("robot_status_t.commanded_position", message.commanded_position,
                  message.num_joints);
  CheckEnumValue("robot_status_t.mode", message.mode,
                 {"MODE_IDLE", "MODE_HOLDING", "MODE_TRACKING", "MODE_FAULT"});
  if ((message.fault_flags & ~kRobotFaultAllFlags) != 0) {
    ThrowExpected("robot_status_t.fault_flags",
                  "a bitmask of FAULT_* flags (within " + std::to_string(kRobotFaultAllFlags) +
                      ")",
                  std::to_string(message.fault_flags));
  }
  CheckNonNegative("robot_status_t.commands_received", message.commands_received);
  CheckNonNegative("robot_status_t.commands_rejected", message.commands_rejected);
  CheckNonNegative("robot_status_t.commands_clamped", message.commands_clamped);
  CheckNonNegative("robot_status_t.commands_stale", message.commands_stale);
  CheckNonNegative("robot_status_t.last_command_utime", message.last_command_utime);
  CheckNonNegative("robot_status_t.commands_unauthenticated", message.commands_unauthenticated);
  CheckNonNegative("robot_status_t.commands_foreign", message.commands_foreign);
}

void CheckCommand(const robot_command_t& message, int expected_num_joints) {
  CheckNonNegative("robot_command_t.utime", message.utime);
  CheckNonNegative("robot_command_t.source_utime", message.source_utime);
  CheckNumJoints("robot_command_t.num_joints", message.num_joints, expected_num_joints);
  CheckJointArray("robot_command_t.position", message.position, message.num_joints);
  CheckJointArray("robot_command_t.velocity", message.velocity, message.num_joints);
}

// The library struct's vectors must agree in size before they can become one num_joints.
void CheckSameSize(const std::string& where, const Eigen::VectorXd& values,
                   const Eigen::VectorXd& position, const std::string& position_name) {
  if (values.size() != position.size()) {
    ThrowExpected(where, std::to_string(position.size()) + " entries (the size of " +
                             position_name + ")",
                  std::to_string(values.size()));
  }
}

}  // namespace

RobotStatus FromLcm(const robot_status_t& message, int expected_num_joints) {
  CheckStatus(message, expected_num_joints);
  RobotStatus status;
  status.joints.utime = message.utime;
  status.joints.position = ToEigen(message.position);
  status.joints.velocity = ToEigen(message.velocity);
  status.commanded_position = ToEigen(message.commanded_position);
  status.mode = static_cast<RobotMode>(message.mode);
  status.fault_flags = message.fault_flags;
  status.commands_received = message.commands_received;
  status.commands_rejected = message.commands_rejected;
  status.commands_clamped = message.commands_clamped;
  status.commands_stale = message.commands_stale;
  status.last_command_utime = message.last_command_utime;
  status.commands_unauthenticated = message.commands_unauthenticated;
  status.commands_foreign = message.commands_foreign;
  status.command_source = LcmText(message.command_source);
  status.last_refusal = LcmText(message.last_refusal);
  return status;
}

robot_status_t ToLcm(const RobotStatus& status) {
  CheckSameSize("RobotStatus.joints.velocity", status.joints.velocity, status.joints.position,
                "joints.position");
  CheckSameSize("RobotStatus.commanded_position", status.commanded_position,
                status.joints.position, "joints.position");
  robot_status_t message{};  // value-initialised: auth (set by the signer) starts zero
  message.utime = status.joints.utime;
  message.num_joints = static_cast<int32_t>(status.joints.position.size());
  message.position = ToStd(status.joints.position);
  message.velocity = ToStd(status.joints.velocity);
  message.commanded_position = ToStd(status.commanded_position);
  message.mode = static_cast<int8_t>(status.mode);
  message.fault_flags = status.fault_flags;
  message.commands_received = status.commands_received;
  message.commands_rejected = status.commands_rejected;
  message.commands_clamped = status.commands_clamped;
  message.commands_stale = status.commands_stale;
  message.last_command_utime = status.last_command_utime;
  message.commands_unauthenticated = status.commands_unauthenticated;
  message.commands_foreign = status.commands_foreign;
  message.command_source = LcmText(status.command_source);
  message.last_refusal = LcmText(status.last_refusal);
  CheckStatus(message, kAnyNumJoints);
  return message;
}

RobotCommand FromLcm(const robot_command_t& message, int expected_num_joints) {
  CheckCommand(message, expected_num_joints);
  RobotCommand command;
  command.utime = message.utime;
  command.source_utime = message.source_utime;
  command.position = ToEigen(message.position);
  command.velocity = ToEigen(message.velocity);
  return command;
}

robot_command_t ToLcm(const RobotCommand& command) {
  CheckSameSize("RobotCommand.velocity", command.velocity, command.position, "position");
  robot_command_t message{};  // value-initialised: auth (set by the signer) starts zero
  message.utime = command.utime;
  message.source_utime = command.source_utime;
  message.num_joints = static_cast<int32_t>(command.position.size());
  message.position = ToStd(command.position);
  message.velocity = ToStd(command.velocity);
  CheckCommand(message, kAnyNumJoints);
  return message;
}

}  // namespace pbvs
