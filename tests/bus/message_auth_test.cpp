#include "bus/message_auth.h"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lcm_bridge/lcm_codec.h"
#include "pbvs/robot_command_t.hpp"
#include "pbvs/target_pose_t.hpp"
#include "test_support/bus_test_support.h"

namespace pbvs {
namespace {

using test::OtherBusKey;
using test::TestBusKey;

constexpr char kChannel[] = "ROBOT_COMMAND";

robot_command_t Command() {
  robot_command_t m{};
  m.utime = 1000;
  m.source_utime = 990;
  m.num_joints = 2;
  m.position = {0.25, -0.5};
  m.velocity = {0.0, 0.1};
  return m;
}

std::string Hex(const uint8_t* data, std::size_t size) {
  static const char* digits = "0123456789abcdef";
  std::string text;
  for (std::size_t i = 0; i < size; ++i) {
    text += digits[data[i] >> 4];
    text += digits[data[i] & 0xF];
  }
  return text;
}

// HMAC-SHA256 known answers (Python: hmac.new(bytes(range(1, 33)), channel + b"\0" + data,
// hashlib.sha256)): the MAC is over the channel, one zero byte and the bytes before the MAC.
TEST(MessageAuthTest, MacIsHmacSha256OfChannelZeroAndTheBytesBeforeIt) {
  const std::string text = "hello bus";
  std::vector<uint8_t> data(text.begin(), text.end());
  data.resize(data.size() + kAuthMacBytes, 0xEE);  // the MAC field's own bytes are not covered
  const MessageMac mac = ComputeMessageMac(TestBusKey(), kChannel, data.data(), data.size());
  EXPECT_EQ(Hex(mac.data(), mac.size()),
            "020a8d4dbdc67a677cafeab1f4301ddd9999adad67eb1809c55955d726d5102f");

  const std::vector<uint8_t> only_mac(kAuthMacBytes, 0);
  const MessageMac empty = ComputeMessageMac(TestBusKey(), "", only_mac.data(), only_mac.size());
  EXPECT_EQ(Hex(empty.data(), empty.size()),
            "ab7d908508b3f307456c8540bfcdb452542c02e053dc161290f15b5bf8716544");
}

TEST(MessageAuthTest, SignedMessageVerifiesAndDecodes) {
  MessageSigner signer(TestBusKey(), "pbvs_controller pid 5", 0xfeedbeef);
  const std::vector<uint8_t> bytes = signer.Encode(kChannel, Command());
  EXPECT_TRUE(MessageMacMatches(TestBusKey(), kChannel, bytes.data(), bytes.size()));
  const MessageMac mac = ComputeMessageMac(TestBusKey(), kChannel, bytes.data(), bytes.size());
  EXPECT_TRUE(std::equal(mac.begin(), mac.end(), bytes.end() - kAuthMacBytes));
  const robot_command_t decoded = DecodeLcm<robot_command_t>(bytes);
  EXPECT_TRUE(std::equal(mac.begin(), mac.end(), std::begin(decoded.auth.mac)));
  EXPECT_EQ(decoded.position, Command().position);
  EXPECT_EQ(decoded.auth.source, "pbvs_controller pid 5");
  EXPECT_EQ(decoded.auth.stream_id, 0xfeedbeef);
  EXPECT_EQ(decoded.auth.sequence, 1);
}

TEST(MessageAuthTest, AnyFlippedBitOfPayloadOrMacFails) {
  MessageSigner signer(TestBusKey(), "source", 1);
  const std::vector<uint8_t> bytes = signer.Encode(kChannel, Command());
  ASSERT_TRUE(MessageMacMatches(TestBusKey(), kChannel, bytes.data(), bytes.size()));
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<uint8_t> altered = bytes;
      altered[i] ^= static_cast<uint8_t>(1 << bit);
      EXPECT_FALSE(MessageMacMatches(TestBusKey(), kChannel, altered.data(), altered.size()))
          << "byte " << i << " bit " << bit << " of " << bytes.size();
    }
  }
}

TEST(MessageAuthTest, DroppedOrAppendedBytesFail) {
  MessageSigner signer(TestBusKey(), "source", 1);
  std::vector<uint8_t> bytes = signer.Encode(kChannel, Command());
  EXPECT_FALSE(MessageMacMatches(TestBusKey(), kChannel, bytes.data(), bytes.size() - 1));
  EXPECT_FALSE(MessageMacMatches(TestBusKey(), kChannel, bytes.data() + 1, bytes.size() - 1));
  bytes.push_back(0);
  EXPECT_FALSE(MessageMacMatches(TestBusKey(), kChannel, bytes.data(), bytes.size()));
}

TEST(MessageAuthTest, AnotherChannelFails) {
  MessageSigner signer(TestBusKey(), "source", 1);
  const std::vector<uint8_t> bytes = signer.Encode(kChannel, Command());
  const std::vector<std::string> channels = {"ROBOT_STATUS",  "ROBOT_COMMAND_", "ROBOT_COMMAN",
                                             "robot_command", "",
                                             std::string(kChannel) + '\0'};
  for (const std::string& channel : channels) {
    EXPECT_FALSE(MessageMacMatches(TestBusKey(), channel, bytes.data(), bytes.size()))
        << "'" << channel << "'";
  }
}

TEST(MessageAuthTest, AnotherKeyFails) {
  MessageSigner signer(TestBusKey(), "source", 1);
  const std::vector<uint8_t> bytes = signer.Encode(kChannel, Command());
  EXPECT_FALSE(MessageMacMatches(OtherBusKey(), kChannel, bytes.data(), bytes.size()));
  for (std::size_t i = 0; i < kBusKeyBytes; ++i) {
    BusKey key = TestBusKey();
    key.bytes[i] ^= 0x80;
    EXPECT_FALSE(MessageMacMatches(key, kChannel, bytes.data(), bytes.size())) << "key byte " << i;
  }
  MessageSigner other(OtherBusKey(), "source", 1);
  const std::vector<uint8_t> other_bytes = other.Encode(kChannel, Command());
  EXPECT_FALSE(MessageMacMatches(TestBusKey(), kChannel, other_bytes.data(), other_bytes.size()));
  EXPECT_TRUE(MessageMacMatches(OtherBusKey(), kChannel, other_bytes.data(), other_bytes.size()));
}

TEST(MessageAuthTest, UnsignedMessageHasAZeroMacThatNeverVerifies) {
  MessageSigner signer(std::nullopt, "no key", 3);
  EXPECT_FALSE(signer.has_key());
  robot_command_t message = Command();
  std::fill(std::begin(message.auth.mac), std::end(message.auth.mac), uint8_t{0xFF});
  const std::vector<uint8_t> bytes = signer.Encode(kChannel, message);
  EXPECT_TRUE(std::all_of(bytes.end() - kAuthMacBytes, bytes.end(), [](uint8_t b) { return b == 0; }));
  EXPECT_FALSE(MessageMacMatches(TestBusKey(), kChannel, bytes.data(), bytes.size()));
  // The stream fields are still filled, so a receiver can say whose message it refused.
  const robot_command_t decoded = DecodeLcm<robot_command_t>(bytes);
  EXPECT_EQ(decoded.auth.source, "no key");
  EXPECT_EQ(decoded.auth.stream_id, 3);
  EXPECT_EQ(decoded.auth.sequence, 1);
}

TEST(MessageAuthTest, ShortBuffersNeverMatchAndCannotBeMaced) {
  const std::vector<uint8_t> bytes(kAuthMacBytes - 1, 0);
  EXPECT_FALSE(MessageMacMatches(TestBusKey(), kChannel, bytes.data(), bytes.size()));
  EXPECT_FALSE(MessageMacMatches(TestBusKey(), kChannel, nullptr, 0));
  EXPECT_THROW(ComputeMessageMac(TestBusKey(), kChannel, bytes.data(), bytes.size()),
               std::invalid_argument);
}

TEST(MessageAuthTest, SignerFillsSourceStreamAndIncreasingSequencePerChannel) {
  MessageSigner signer(TestBusKey(), "pbvs_estimator pid 9", 0x1234);
  EXPECT_TRUE(signer.has_key());
  EXPECT_EQ(signer.source(), "pbvs_estimator pid 9");
  EXPECT_EQ(signer.stream_id(), 0x1234u);
  // Whatever the caller left in auth is replaced.
  robot_command_t message = Command();
  message.auth.source = "forged";
  message.auth.stream_id = 77;
  message.auth.sequence = 1000;
  target_pose_t pose{};
  for (int64_t expected = 1; expected <= 5; ++expected) {
    const std::vector<uint8_t> command = signer.Encode(kChannel, message);
    const robot_command_t decoded = DecodeLcm<robot_command_t>(command);
    EXPECT_EQ(decoded.auth.source, "pbvs_estimator pid 9");
    EXPECT_EQ(decoded.auth.stream_id, 0x1234);
    EXPECT_EQ(decoded.auth.sequence, expected);
    EXPECT_TRUE(MessageMacMatches(TestBusKey(), kChannel, command.data(), command.size()));
    // Each channel counts on its own: TARGET_POSE is at half the rate here.
    if (expected % 2 == 0) {
      const std::vector<uint8_t> bytes = signer.Encode("TARGET_POSE", pose);
      EXPECT_EQ(DecodeLcm<target_pose_t>(bytes).auth.sequence, expected / 2);
      EXPECT_TRUE(MessageMacMatches(TestBusKey(), "TARGET_POSE", bytes.data(), bytes.size()));
    }
  }
}

TEST(MessageAuthTest, SameMessageTwiceGetsDifferentMacs) {
  // The sequence number is covered: a later message is not a copy of an earlier one.
  MessageSigner signer(TestBusKey(), "source", 1);
  const std::vector<uint8_t> first = signer.Encode(kChannel, Command());
  const std::vector<uint8_t> second = signer.Encode(kChannel, Command());
  ASSERT_EQ(first.size(), second.size());
  EXPECT_FALSE(std::equal(first.end() - kAuthMacBytes, first.end(), second.end() - kAuthMacBytes));
}

}  // namespace
}  // namespace pbvs
