#pragma once
// The protocol layer of the arm driver template: what the lines on the transport mean. This
// is the file a driver author replaces with their arm's protocol; the rest of the driver
// (ArmDriver, the contract, the bus) stays. The template's own protocol, "PBVS-ARM/1", is
// what pbvs_arm_emulator speaks, and what an arm's controller script can speak too:
//
//   driver -> arm                          arm -> driver
//   READ <id>                              STATE <id> OK q1 ... qn   (rad, the encoders)
//                                          STATE <id> FAULT <words>  (e-stop, drive error)
//   MOVE <id> q1 ... qn v1 ... vn          OK <id> | ERR <id> <words>  (rad, rad/s)
//   STOP <id>                              OK <id> | ERR <id> <words>  (brake, hold there)
//
// One request, one reply, ASCII lines of at most kMaxArmLineBytes. <id> counts the
// driver's requests: a reply that comes after its request timed out carries an older id and
// is dropped, so a late reply is never taken for the next request's. Every reply is parsed
// with its count and every number checked before use: a confused controller is an error
// with what was expected and what came, never a NaN on the bus.

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace pbvs {

struct ArmState {
  int64_t id = 0;  // of the request answered
  bool fault = false;
  std::string fault_reason;  // when fault
  Eigen::VectorXd position;  // rad, when not fault
};

enum class ArmRequestKind { kRead, kMove, kStop };
struct ArmRequest {
  ArmRequestKind kind = ArmRequestKind::kRead;
  int64_t id = 0;
  Eigen::VectorXd position;  // rad, kMove
  Eigen::VectorXd velocity;  // rad/s, kMove
};

// The driver's side.
std::string FormatReadRequest(int64_t id);
std::string FormatMoveRequest(int64_t id, const Eigen::VectorXd& position,
                              const Eigen::VectorXd& velocity);
std::string FormatStopRequest(int64_t id);
// The id a reply answers (its second word), or -1 if it has none: to drop late replies.
int64_t ReplyId(const std::string& line);
// Throws std::runtime_error ("arm reply: expected ..., received '...'") for anything but
// STATE <id> OK with n finite angles or STATE <id> FAULT.
ArmState ParseStateReply(const std::string& line, int num_joints);
// OK <id>: returns. ERR or anything else: throws std::runtime_error with the arm's words.
void ParseAck(const std::string& line);

// The arm's side (the emulator). Throws std::invalid_argument naming what is wrong.
ArmRequest ParseRequest(const std::string& line, int num_joints);
std::string FormatStateReply(const ArmState& state);
// "OK <id>", or "ERR <id> <error>" when error is not empty.
std::string FormatAck(int64_t id, const std::string& error = "");

}  // namespace pbvs
