#include "lcm_bridge/lcm_codec.h"

#include <cstring>

#include <gtest/gtest.h>

#include "lcm_bridge/lcm_test_helpers.h"
#include "pbvs/image_t.hpp"
#include "pbvs/robot_command_t.hpp"

namespace pbvs {
namespace {

robot_command_t MakeCommand() {
  robot_command_t message;
  message.utime = 10;
  message.source_utime = 9;
  message.num_joints = 2;
  message.position = {0.5, -0.5};
  message.velocity = {0.0, 0.1};
  return message;
}

TEST(LcmCodecTest, EncodeThenDecodeGivesTheSameBytes) {
  const std::vector<uint8_t> bytes = EncodeLcm(MakeCommand());
  EXPECT_EQ(static_cast<int>(bytes.size()), MakeCommand().getEncodedSize());
  const robot_command_t decoded = DecodeLcm<robot_command_t>(bytes);
  EXPECT_EQ(decoded.position, MakeCommand().position);
  EXPECT_EQ(EncodeLcm(decoded), bytes);
}

TEST(LcmCodecTest, RejectsTruncatedTrailingAndForeignBytes) {
  std::vector<uint8_t> bytes = EncodeLcm(MakeCommand());
  std::vector<uint8_t> truncated(bytes.begin(), bytes.end() - 1);
  EXPECT_REJECTED(DecodeLcm<robot_command_t>(truncated),
                  "the message is truncated");
  std::vector<uint8_t> trailing = bytes;
  trailing.push_back(0);
  EXPECT_REJECTED(DecodeLcm<robot_command_t>(trailing), "trailing bytes");
  // Another type's fingerprint: never decoded as a command.
  EXPECT_REJECTED(DecodeLcm<image_t>(bytes), "DecodeLcm<image_t>");
  EXPECT_REJECTED(DecodeLcm<robot_command_t>(nullptr, 0), "received 0 bytes");
}

TEST(LcmCodecTest, RejectsACorruptNegativeArraySize) {
  robot_command_t message = MakeCommand();
  message.num_joints = 0;
  message.position.clear();
  message.velocity.clear();
  std::vector<uint8_t> bytes = EncodeLcm(message);
  // Layout: 8-byte fingerprint, utime, source_utime, then num_joints (big-endian int32),
  // then the (empty) arrays and the auth trailer.
  const std::size_t num_joints_offset = 8 + 8 + 8;
  ASSERT_GT(bytes.size(), num_joints_offset + 4);
  std::memset(bytes.data() + num_joints_offset, 0xFF, 4);  // -1
  EXPECT_REJECTED(DecodeLcm<robot_command_t>(bytes), "robot_command_t.num_joints: expected 0..16");
}

}  // namespace
}  // namespace pbvs
