#include "sim/robot/arm_emulator.h"

#include <stdexcept>

#include "robot_driver/arm_protocol.h"

namespace pbvs {
namespace {

const RobotSimOptions& Validated(const RobotSimOptions& options) {
  options.Validate();
  return options;
}

}  // namespace

ArmEmulator::ArmEmulator(const RobotSimOptions& options)
    : options_(Validated(options)),
      servo_(MakeServoOptions(options_), options_.StartPosition()),
      encoder_(MakeEncoderOptions(options_), static_cast<int>(options_.robot.arm.joints.size())) {}

std::string ArmEmulator::Handle(const std::string& line, int64_t now_utime) {
  ++requests_;
  const int n = static_cast<int>(options_.robot.arm.joints.size());
  ArmRequest request;
  try {
    request = ParseRequest(line, n);
  } catch (const std::invalid_argument& e) {
    ++errors_;
    return FormatAck(ReplyId(line) >= 0 ? ReplyId(line) : 0, e.what());
  }
  switch (request.kind) {
    case ArmRequestKind::kRead: {
      ArmState state;
      state.id = request.id;
      state.fault = !fault_.empty();
      state.fault_reason = fault_;
      if (!state.fault) state.position = encoder_.Read(servo_.position(), now_utime).position;
      return FormatStateReply(state);
    }
    case ArmRequestKind::kMove: {
      if (!fault_.empty()) return FormatAck(request.id, "faulted: " + fault_);
      // A controller keeps its own limits whatever the driver sends.
      for (int i = 0; i < n; ++i) {
        const DhJoint& joint = options_.robot.arm.joints[i];
        if (request.position[i] < joint.min_position || request.position[i] > joint.max_position) {
          ++errors_;
          return FormatAck(request.id, "joint " + joint.name + " target beyond its limits");
        }
      }
      servo_.SetSetpoint(request.position);
      return FormatAck(request.id);
    }
    case ArmRequestKind::kStop:
      servo_.Stop();
      return FormatAck(request.id);
  }
  return FormatAck(request.id, "unknown request");
}

}  // namespace pbvs
