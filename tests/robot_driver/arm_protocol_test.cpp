#include "robot_driver/arm_protocol.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;

TEST(ArmProtocolTest, RequestsAndRepliesRoundTripExactly) {
  Eigen::VectorXd q(3), v(3);
  q << 0.1, -1.0 / 3.0, 2.5e-9;
  v << 0.0, 1.25, -2.0;
  const ArmRequest move = ParseRequest(FormatMoveRequest(42, q, v), 3);
  EXPECT_EQ(move.kind, ArmRequestKind::kMove);
  EXPECT_EQ(move.id, 42);
  EXPECT_EQ(move.position, q);  // %.17g: bit for bit
  EXPECT_EQ(move.velocity, v);
  EXPECT_EQ(ParseRequest(FormatReadRequest(7), 3).kind, ArmRequestKind::kRead);
  EXPECT_EQ(ParseRequest(FormatStopRequest(8), 3).kind, ArmRequestKind::kStop);

  ArmState state;
  state.id = 9;
  state.position = q;
  const ArmState back = ParseStateReply(FormatStateReply(state), 3);
  EXPECT_EQ(back.id, 9);
  EXPECT_FALSE(back.fault);
  EXPECT_EQ(back.position, q);
  state.fault = true;
  state.fault_reason = "emergency stop pressed";
  const ArmState fault = ParseStateReply(FormatStateReply(state), 3);
  EXPECT_TRUE(fault.fault);
  EXPECT_EQ(fault.fault_reason, "emergency stop pressed");
  EXPECT_NO_THROW(ParseAck(FormatAck(3)));
  EXPECT_EQ(ReplyId(FormatAck(3)), 3);
  EXPECT_EQ(ReplyId("garbage"), -1);
}

TEST(ArmProtocolTest, AConfusedControllerIsAnErrorSayingWhatCame) {
  auto state_error = [](const std::string& line) {
    return test::ErrorOf<std::runtime_error>([&] { ParseStateReply(line, 3); });
  };
  EXPECT_TRUE(Contains(state_error("STATE 1 OK 0.1 0.2"), "expected 'STATE <id> OK' and 3 finite"));
  EXPECT_TRUE(Contains(state_error("STATE 1 OK 0.1 nan 0.2"), "received 'STATE 1 OK 0.1 nan 0.2'"));
  EXPECT_TRUE(Contains(state_error("STATE 1 OK 0.1 1e999 0.2"), "finite angles"));
  EXPECT_TRUE(Contains(state_error("OK 4"), "received 'OK 4'"));
  EXPECT_TRUE(Contains(state_error(std::string(500, 'x')), "..."));  // cut short in the message
  EXPECT_TRUE(Contains(test::ErrorOf<std::runtime_error>([] { ParseAck("ERR 5 joint 2 too hot"); }),
                       "the arm refused: joint 2 too hot"));
  EXPECT_TRUE(Contains(test::ErrorOf<std::runtime_error>([] { ParseAck("STATE 5 OK 1 2 3"); }),
                       "expected 'OK <id>' or 'ERR <id> <reason>'"));
  EXPECT_TRUE(Contains(test::ErrorOf<std::invalid_argument>([] { ParseRequest("MOVE 1 0 0", 3); }),
                       "MOVE: expected an id, 3 angles and 3 speeds"));
  EXPECT_TRUE(Contains(test::ErrorOf<std::invalid_argument>([] { ParseRequest("READ", 3); }),
                       "a request id"));
  EXPECT_TRUE(Contains(test::ErrorOf<std::invalid_argument>([] { ParseRequest("JUMP 1", 3); }),
                       "expected READ, MOVE or STOP"));
}

}  // namespace
}  // namespace pbvs
