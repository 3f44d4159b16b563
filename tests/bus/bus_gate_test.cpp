#include "bus/bus_gate.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bus/message_auth.h"
#include "lcm_bridge/lcm_codec.h"
#include "lcm_bridge/lcm_test_helpers.h"
#include "pbvs/image_t.hpp"
#include "pbvs/robot_status_t.hpp"
#include "pbvs/target_pose_t.hpp"
#include "test_support/allocation_guard.h"
#include "test_support/bus_test_support.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;
using test::OtherBusKey;
using test::TestBusKey;
using test::TestPublisher;

constexpr char kStatus[] = "ROBOT_STATUS";
constexpr char kPose[] = "TARGET_POSE";
constexpr int64_t kNow = 100'000'000;  // us, the receiver's clock
constexpr int64_t kSecond = 1'000'000;

// robot_status_t has no publish_utime: its utime is the send time the window judges.
robot_status_t Status(int64_t utime) {
  robot_status_t m{};
  m.utime = utime;
  m.num_joints = 3;
  m.position = {0.1, 0.2, 0.3};
  m.velocity = {0.0, 0.0, 0.0};
  m.commanded_position = {0.1, 0.2, 0.3};
  m.mode = robot_status_t::MODE_HOLDING;
  return m;
}

// target_pose_t has both: publish_utime is the send time, utime the image's exposure.
target_pose_t Pose(int64_t utime, int64_t publish_utime) {
  target_pose_t m{};
  m.utime = utime;
  m.publish_utime = publish_utime;
  m.status = target_pose_t::STATUS_TRACKING;
  m.p_EO[2] = 0.3;
  m.num_features_used = 4;
  return m;
}

BusGate Gate(BusGateOptions options = {}) { return BusGate(options, TestBusKey()); }

Admission<robot_status_t> AdmitStatus(BusGate* gate, const std::vector<uint8_t>& bytes,
                                      int64_t now = kNow) {
  return gate->Admit<robot_status_t>(kStatus, bytes.data(), bytes.size(), now);
}

Admission<target_pose_t> AdmitPose(BusGate* gate, const std::vector<uint8_t>& bytes,
                                   int64_t now = kNow) {
  return gate->Admit<target_pose_t>(kPose, bytes.data(), bytes.size(), now);
}

const BusInputCounters& CountersOf(const BusGate& gate, const std::string& channel = kStatus) {
  return gate.inputs().at(channel);
}

void ExpectCounters(const BusInputCounters& c, int64_t accepted, int64_t malformed,
                    int64_t unauthenticated, int64_t replayed, int64_t foreign,
                    int64_t out_of_window, int64_t invalid) {
  EXPECT_EQ(c.accepted, accepted);
  EXPECT_EQ(c.malformed, malformed);
  EXPECT_EQ(c.unauthenticated, unauthenticated);
  EXPECT_EQ(c.replayed, replayed);
  EXPECT_EQ(c.foreign, foreign);
  EXPECT_EQ(c.out_of_window, out_of_window);
  EXPECT_EQ(c.invalid, invalid);
  EXPECT_EQ(c.refused(), malformed + unauthenticated + replayed + foreign + out_of_window + invalid);
}

template <typename Message>
void ExpectRefused(const Admission<Message>& admission, BusRefusal refusal,
                   const std::string& reason_part) {
  EXPECT_FALSE(admission);
  EXPECT_FALSE(admission.message.has_value());
  EXPECT_EQ(admission.refusal, refusal) << ToString(admission.refusal) << ": " << admission.reason;
  EXPECT_TRUE(Contains(admission.reason, reason_part));
}

// ---------------------------------------------------------------------------------------------

TEST(BusGateTest, InvalidOptionsAreRefusedNamingTheField) {
  auto expect_refused = [](const BusGateOptions& options, const std::string& part) {
    EXPECT_REJECTED(BusGate(options, TestBusKey()), part);
  };
  for (const double bad : {0.0, -0.1, 60.01, std::nan(""), std::numeric_limits<double>::infinity()}) {
    BusGateOptions o;
    o.window.max_future_s = bad;
    expect_refused(o, "time_window.max_future_s: expected a time in (0, 60] s");
  }
  for (const double bad : {0.0, -1.0, 3600.5, std::nan("")}) {
    BusGateOptions o;
    o.window.max_age_s = bad;
    expect_refused(o, "time_window.max_age_s: expected a time in (0, 3600] s");
  }
  for (const double bad : {0.0, -1.5, 3601.0, std::nan("")}) {
    BusGateOptions o;
    o.stream_takeover_s = bad;
    expect_refused(o, "stream_takeover_s: expected a time in (0, 3600] s");
  }
  BusGateOptions limits;
  limits.limits.max_features = 0;
  expect_refused(limits, "WireLimits.max_features: expected > 0, received 0");
  // The edges are valid.
  BusGateOptions edges;
  edges.window.max_future_s = 60.0;
  edges.window.max_age_s = 3600.0;
  edges.stream_takeover_s = 3600.0;
  EXPECT_NO_THROW(BusGate(edges, TestBusKey()));
  EXPECT_NO_THROW(BusGate(BusGateOptions(), std::nullopt));
}

TEST(BusGateTest, AcceptsASignedMessageInTheWindow) {
  BusGate gate = Gate();
  gate.Watch(kPose);
  EXPECT_TRUE(gate.has_key());
  TestPublisher robot("robot sim pid 3", 0x42);
  const Admission<robot_status_t> admission = AdmitStatus(&gate, robot.Bytes(kStatus, Status(kNow)));
  ASSERT_TRUE(admission) << admission.reason;
  EXPECT_EQ(admission.refusal, BusRefusal::kNone);
  EXPECT_EQ(admission.reason, "");
  EXPECT_EQ(admission.message->position, Status(kNow).position);
  EXPECT_EQ(admission.message->auth.source, "robot sim pid 3");
  EXPECT_EQ(admission.note, "ROBOT_STATUS: following 'robot sim pid 3' (stream 0000000000000042)");
  const BusInputCounters& c = CountersOf(gate);
  ExpectCounters(c, 1, 0, 0, 0, 0, 0, 0);
  EXPECT_EQ(c.last_accepted_utime, kNow);
  EXPECT_EQ(c.stream_source, "robot sim pid 3");
  EXPECT_EQ(c.last_refusal, "");
  // The next one is no news.
  const Admission<robot_status_t> next =
      AdmitStatus(&gate, robot.Bytes(kStatus, Status(kNow + 10'000)), kNow + 10'000);
  ASSERT_TRUE(next);
  EXPECT_EQ(next.note, "");
  EXPECT_EQ(CountersOf(gate).last_accepted_utime, kNow + 10'000);
  // A watched channel is listed before its first message, with zero counts.
  ExpectCounters(CountersOf(gate, kPose), 0, 0, 0, 0, 0, 0, 0);
}

TEST(BusGateTest, StampsAreJudgedAgainstTheReceiversClock) {
  BusGate gate = Gate();  // +0.1 s, -1 s
  TestPublisher robot("robot");
  auto admit = [&](int64_t utime) { return AdmitStatus(&gate, robot.Bytes(kStatus, Status(utime))); };
  EXPECT_TRUE(admit(kNow + 100'000));      // exactly max_future_s ahead
  EXPECT_TRUE(admit(kNow - kSecond));      // exactly max_age_s behind
  ExpectRefused(admit(kNow + 100'001), BusRefusal::kOutOfWindow,
                "ROBOT_STATUS: utime 0.100 s ahead of this receiver's clock (window +0.100 s)");
  ExpectRefused(admit(kNow - kSecond - 1), BusRefusal::kOutOfWindow,
                "ROBOT_STATUS: utime 1.000 s behind this receiver's clock (window -1.000 s)");
  ExpectRefused(admit(kNow + 3600 * kSecond), BusRefusal::kOutOfWindow, "3600.000 s ahead");
  ExpectRefused(admit(0), BusRefusal::kOutOfWindow, "100.000 s behind");
  ExpectCounters(CountersOf(gate), 2, 0, 0, 0, 0, 4, 0);
}

TEST(BusGateTest, PublishUtimeIsTheSendTimeAndUtimeMayNotBeAhead) {
  BusGate gate = Gate();
  TestPublisher estimator("estimator");
  auto admit = [&](int64_t utime, int64_t publish) {
    return AdmitPose(&gate, estimator.Bytes(kPose, Pose(utime, publish)));
  };
  // An exposure 5 s old published now: fine (the window is on the send time).
  EXPECT_TRUE(admit(kNow - 5 * kSecond, kNow));
  ExpectRefused(admit(kNow, kNow - 2 * kSecond), BusRefusal::kOutOfWindow,
                "TARGET_POSE: publish_utime 2.000 s behind this receiver's clock");
  ExpectRefused(admit(kNow, kNow + kSecond), BusRefusal::kOutOfWindow,
                "TARGET_POSE: publish_utime 1.000 s ahead of this receiver's clock");
  // Published now, but its utime in the future: an absurd stamp that would become the
  // reference later poses are ordered against.
  ExpectRefused(admit(kNow + 10 * kSecond, kNow), BusRefusal::kOutOfWindow,
                "TARGET_POSE: utime 10.000 s ahead of this receiver's clock (window +0.100 s)");
  ExpectCounters(CountersOf(gate, kPose), 1, 0, 0, 0, 0, 3, 0);
}

// Extreme stamps (int64 limits) are refused and do not overflow the window arithmetic into an
// acceptance.
TEST(BusGateTest, ExtremeStampsAreRefused) {
  BusGate gate = Gate();
  TestPublisher robot("robot");
  TestPublisher estimator("estimator");
  for (const int64_t stamp : {std::numeric_limits<int64_t>::max(), std::numeric_limits<int64_t>::min(),
                              std::numeric_limits<int64_t>::min() + 1, int64_t{-1}}) {
    SCOPED_TRACE(stamp);
    ExpectRefused(AdmitStatus(&gate, robot.Bytes(kStatus, Status(stamp))), BusRefusal::kOutOfWindow,
                  "ROBOT_STATUS: utime ");
    ExpectRefused(AdmitPose(&gate, estimator.Bytes(kPose, Pose(kNow, stamp))),
                  BusRefusal::kOutOfWindow, "TARGET_POSE: publish_utime ");
  }
  ExpectRefused(AdmitPose(&gate, estimator.Bytes(kPose, Pose(std::numeric_limits<int64_t>::max(), kNow))),
                BusRefusal::kOutOfWindow, "TARGET_POSE: utime ");
  // A stamp far in the past says so (not "ahead").
  ExpectRefused(AdmitStatus(&gate, robot.Bytes(kStatus, Status(std::numeric_limits<int64_t>::min()))),
                BusRefusal::kOutOfWindow, " behind this receiver's clock");
  // The good ones after all that are accepted: nothing absurd became a reference.
  EXPECT_TRUE(AdmitStatus(&gate, robot.Bytes(kStatus, Status(kNow))));
  EXPECT_TRUE(AdmitPose(&gate, estimator.Bytes(kPose, Pose(kNow, kNow))));
}

// The messages refused for their stamps must not become the stream's ordering reference: the
// signer's later-numbered message stamped absurdly, then the earlier-numbered good ones.
TEST(BusGateTest, AMessageOutsideTheWindowNeverBecomesTheReference) {
  for (const int64_t bad_stamp : {kNow + 60 * kSecond, kNow - 60 * kSecond}) {
    SCOPED_TRACE(bad_stamp);
    BusGate gate = Gate();
    MessageSigner signer(TestBusKey(), "robot", 7);
    const std::vector<uint8_t> first = signer.Encode(kStatus, Status(kNow));
    const std::vector<uint8_t> second = signer.Encode(kStatus, Status(kNow));
    const std::vector<uint8_t> absurd = signer.Encode(kStatus, Status(bad_stamp));  // sequence 3
    ExpectRefused(AdmitStatus(&gate, absurd), BusRefusal::kOutOfWindow, "receiver's clock");
    EXPECT_EQ(CountersOf(gate).stream_source, "");  // not followed for it
    EXPECT_TRUE(AdmitStatus(&gate, first));
    EXPECT_TRUE(AdmitStatus(&gate, second));
    ExpectCounters(CountersOf(gate), 2, 0, 0, 0, 0, 1, 0);
  }
  // Nor the followed stream: an out-of-window message of a second publisher first, then the
  // real one is followed (not foreign).
  BusGate gate = Gate();
  TestPublisher intruder("intruder", 0xBAD);
  TestPublisher robot("robot", 0x600D);
  ExpectRefused(AdmitStatus(&gate, intruder.Bytes(kStatus, Status(kNow + 60 * kSecond))),
                BusRefusal::kOutOfWindow, "ahead");
  const Admission<robot_status_t> admitted = AdmitStatus(&gate, robot.Bytes(kStatus, Status(kNow)));
  ASSERT_TRUE(admitted) << admitted.reason;
  EXPECT_TRUE(Contains(admitted.note, "following 'robot'"));
  // A pose whose utime alone is absurd is not the reference either.
  MessageSigner signer(TestBusKey(), "estimator", 9);
  const std::vector<uint8_t> good = signer.Encode(kPose, Pose(kNow, kNow));
  const std::vector<uint8_t> bad = signer.Encode(kPose, Pose(kNow + 60 * kSecond, kNow));
  ExpectRefused(AdmitPose(&gate, bad), BusRefusal::kOutOfWindow, "utime 60.000 s ahead");
  EXPECT_TRUE(AdmitPose(&gate, good));
}

TEST(BusGateTest, ReplayedMessagesAreRefused) {
  BusGate gate = Gate();
  MessageSigner signer(TestBusKey(), "robot", 7);
  const std::vector<uint8_t> first = signer.Encode(kStatus, Status(kNow));
  const std::vector<uint8_t> second = signer.Encode(kStatus, Status(kNow));
  ASSERT_TRUE(AdmitStatus(&gate, second));
  ExpectRefused(AdmitStatus(&gate, second, kNow + 1), BusRefusal::kReplayed,
                "ROBOT_STATUS: sequence 2 of 'robot' (stream 0000000000000007) is not after the "
                "last accepted 2 (replayed or reordered)");
  ExpectRefused(AdmitStatus(&gate, first, kNow + 2), BusRefusal::kReplayed, "sequence 1");
  ExpectCounters(CountersOf(gate), 1, 0, 0, 2, 0, 0, 0);
  EXPECT_TRUE(Contains(CountersOf(gate).last_refusal, "sequence 1"));
}

TEST(BusGateTest, SecondStreamIsForeignUntilTheFirstIsSilentForTheTakeoverTime) {
  BusGate gate = Gate();  // stream_takeover_s 1.5
  TestPublisher first("robot sim A", 1);
  TestPublisher second("robot sim B", 2);
  ASSERT_TRUE(AdmitStatus(&gate, first.Bytes(kStatus, Status(kNow))));
  const int64_t t1 = kNow + kSecond / 2;
  ExpectRefused(AdmitStatus(&gate, second.Bytes(kStatus, Status(t1)), t1), BusRefusal::kForeign,
                "ROBOT_STATUS: second publisher 'robot sim B' (stream 0000000000000002) while "
                "following 'robot sim A'");
  EXPECT_EQ(CountersOf(gate).stream_source, "robot sim A");
  const int64_t t2 = kNow + 1'499'999;
  ExpectRefused(AdmitStatus(&gate, second.Bytes(kStatus, Status(t2)), t2), BusRefusal::kForeign,
                "second publisher");
  const int64_t t3 = kNow + 1'500'000;
  const Admission<robot_status_t> takeover = AdmitStatus(&gate, second.Bytes(kStatus, Status(t3)), t3);
  ASSERT_TRUE(takeover) << takeover.reason;
  EXPECT_TRUE(Contains(takeover.note, "ROBOT_STATUS: now following 'robot sim B'"));
  EXPECT_TRUE(Contains(takeover.note, "replacing 'robot sim A'"));
  EXPECT_EQ(CountersOf(gate).stream_source, "robot sim B");
  // And now A is the second publisher.
  ExpectRefused(AdmitStatus(&gate, first.Bytes(kStatus, Status(t3)), t3), BusRefusal::kForeign,
                "second publisher 'robot sim A'");
  ExpectCounters(CountersOf(gate), 2, 0, 0, 0, 3, 0, 0);
}

TEST(BusGateTest, UnauthenticatedMessagesAreRefused) {
  BusGate gate = Gate();
  TestPublisher other_run("other run", 5, OtherBusKey());
  TestPublisher unsigned_publisher("no key", 6, std::nullopt);
  TestPublisher robot("robot", 7);
  ExpectRefused(AdmitStatus(&gate, other_run.Bytes(kStatus, Status(kNow))),
                BusRefusal::kUnauthenticated,
                "ROBOT_STATUS: the MAC of a message from 'other run' (stream 0000000000000005) "
                "does not verify");
  ExpectRefused(AdmitStatus(&gate, unsigned_publisher.Bytes(kStatus, Status(kNow))),
                BusRefusal::kUnauthenticated, "'no key' (stream 0000000000000006) does not verify");
  // Signed for another channel.
  ExpectRefused(AdmitStatus(&gate, robot.Bytes("ROBOT_STATUS_COPY", Status(kNow))),
                BusRefusal::kUnauthenticated, "does not verify");
  // Altered after signing (a joint angle).
  std::vector<uint8_t> altered = robot.Bytes(kStatus, Status(kNow));
  altered[8 + 8 + 4] ^= 0x01;
  ExpectRefused(AdmitStatus(&gate, altered), BusRefusal::kUnauthenticated, "does not verify");
  ExpectCounters(CountersOf(gate), 0, 0, 4, 0, 0, 0, 0);
  EXPECT_EQ(CountersOf(gate).stream_source, "");
  // None of them became the followed stream: the real publisher is followed.
  const Admission<robot_status_t> admitted = AdmitStatus(&gate, robot.Bytes(kStatus, Status(kNow)));
  ASSERT_TRUE(admitted) << admitted.reason;
  EXPECT_TRUE(Contains(admitted.note, "following 'robot'"));
}

TEST(BusGateTest, ForgedSequenceNumbersDoNotAdvanceTheStream) {
  // Another key claiming the followed stream's id with a sequence far ahead: refused, and the
  // real stream's next message is still accepted.
  BusGate gate = Gate();
  MessageSigner real(TestBusKey(), "robot", 7);
  MessageSigner forger(OtherBusKey(), "robot", 7);
  ASSERT_TRUE(AdmitStatus(&gate, real.Encode(kStatus, Status(kNow))));
  std::vector<uint8_t> forged;
  for (int i = 0; i < 100; ++i) forged = forger.Encode(kStatus, Status(kNow));
  ExpectRefused(AdmitStatus(&gate, forged), BusRefusal::kUnauthenticated, "does not verify");
  EXPECT_TRUE(AdmitStatus(&gate, real.Encode(kStatus, Status(kNow))));
}

TEST(BusGateTest, WithoutAKeyEveryMessageIsRefusedSayingWhy) {
  const std::string why = "no bus key: PBVS_BUS_KEY_FILE is not set";
  BusGate gate(BusGateOptions(), std::nullopt, why);
  EXPECT_FALSE(gate.has_key());
  EXPECT_EQ(gate.no_key_reason(), why);
  TestPublisher robot("robot", 7);
  TestPublisher other("other", 8, OtherBusKey());
  TestPublisher unsigned_publisher("no key", 9, std::nullopt);
  for (TestPublisher* publisher : {&robot, &other, &unsigned_publisher}) {
    ExpectRefused(AdmitStatus(&gate, publisher->Bytes(kStatus, Status(kNow))),
                  BusRefusal::kUnauthenticated,
                  "ROBOT_STATUS: " + why + ": cannot authenticate a message from '");
  }
  // A malformed one is still malformed (decoding comes first).
  const std::vector<uint8_t> garbage = {1, 2, 3};
  ExpectRefused(AdmitStatus(&gate, garbage), BusRefusal::kMalformed, "DecodeLcm<robot_status_t>");
  ExpectCounters(CountersOf(gate), 0, 1, 3, 0, 0, 0, 0);
  // Without a reason given, a default one.
  BusGate bare(BusGateOptions(), std::nullopt);
  EXPECT_EQ(bare.no_key_reason(), "no bus key");
  ExpectRefused(AdmitStatus(&bare, robot.Bytes(kStatus, Status(kNow))), BusRefusal::kUnauthenticated,
                "ROBOT_STATUS: no bus key: cannot authenticate");
}

TEST(BusGateTest, ReadersThatDoNotRequireAuthenticationStillApplyTheWindow) {
  // The viewer without the run's key: unsigned and foreign-key messages are shown, streams
  // are not followed, but stamps and sizes are still checked.
  BusGateOptions options;
  options.require_authentication = false;
  BusGate gate(options, std::nullopt);
  TestPublisher unsigned_publisher("no key", 6, std::nullopt);
  TestPublisher other("other", 8, OtherBusKey());
  EXPECT_TRUE(AdmitStatus(&gate, unsigned_publisher.Bytes(kStatus, Status(kNow))));
  EXPECT_TRUE(AdmitStatus(&gate, other.Bytes(kStatus, Status(kNow))));
  const std::vector<uint8_t> once = other.Bytes(kStatus, Status(kNow));
  EXPECT_TRUE(AdmitStatus(&gate, once));
  EXPECT_TRUE(AdmitStatus(&gate, once));  // no stream bookkeeping without authentication
  ExpectRefused(AdmitStatus(&gate, other.Bytes(kStatus, Status(kNow + kSecond))),
                BusRefusal::kOutOfWindow, "ahead");
  ExpectRefused(AdmitStatus(&gate, std::vector<uint8_t>{0, 1}), BusRefusal::kMalformed,
                "DecodeLcm");
  ExpectCounters(CountersOf(gate), 4, 1, 0, 0, 0, 1, 0);
  EXPECT_EQ(CountersOf(gate).stream_source, "no key");  // the first source heard
}

TEST(BusGateTest, MalformedMessagesAreRefusedWithoutAllocatingWhatTheyClaim) {
  BusGateOptions options;
  options.limits.max_joints = 6;
  BusGate gate = Gate(options);
  TestPublisher robot("robot", 7);
  const std::vector<uint8_t> good = robot.Bytes(kStatus, Status(kNow));
  test::AllocationGuard guard;
  ExpectRefused(AdmitStatus(&gate, std::vector<uint8_t>{}), BusRefusal::kMalformed,
                "ROBOT_STATUS: DecodeLcm<robot_status_t>: robot_status_t: expected at least the "
                "8-byte fingerprint, received 0 bytes");
  ExpectRefused(AdmitStatus(&gate, std::vector<uint8_t>(good.begin(), good.end() - 1)),
                BusRefusal::kMalformed, "the message is truncated");
  std::vector<uint8_t> huge = good;
  for (int i = 0; i < 4; ++i) huge[16 + i] = i == 0 ? 0x10 : 0;  // num_joints = 2^28
  ExpectRefused(AdmitStatus(&gate, huge), BusRefusal::kMalformed,
                "robot_status_t.num_joints: expected 0..6 (at most 6 joints), received 268435456");
  // The receiver's narrowed limit: 7 joints from a 6-joint arm's point of view.
  robot_status_t seven = Status(kNow);
  seven.num_joints = 7;
  seven.position.resize(7);
  seven.velocity.resize(7);
  seven.commanded_position.resize(7);
  ExpectRefused(AdmitStatus(&gate, robot.Bytes(kStatus, seven)), BusRefusal::kMalformed,
                "robot_status_t.num_joints: expected 0..6 (at most 6 joints), received 7");
  // Another type's bytes on the channel.
  image_t image{};
  ExpectRefused(AdmitStatus(&gate, robot.Bytes(kStatus, image)), BusRefusal::kMalformed,
                "expected the fingerprint of robot_status_t");
  EXPECT_EQ(guard.refused(), 0);
  ExpectCounters(CountersOf(gate), 0, 5, 0, 0, 0, 0, 0);
  // Malformed messages do not disturb the stream: the good one (sequence 1) is accepted.
  EXPECT_TRUE(AdmitStatus(&gate, good));
}

TEST(BusGateTest, CountsEveryKindAndKeepsTheLatestReason) {
  BusGate gate = Gate();
  TestPublisher robot("robot", 1);
  TestPublisher second("second", 2);
  TestPublisher other_run("other run", 3, OtherBusKey());
  std::vector<uint8_t> replayable;
  for (int i = 0; i < 3; ++i) {
    replayable = robot.Bytes(kStatus, Status(kNow));
    ASSERT_TRUE(AdmitStatus(&gate, replayable));
  }
  AdmitStatus(&gate, {0xde, 0xad});
  AdmitStatus(&gate, {});
  AdmitStatus(&gate, other_run.Bytes(kStatus, Status(kNow)));
  AdmitStatus(&gate, replayable);
  AdmitStatus(&gate, replayable);
  AdmitStatus(&gate, second.Bytes(kStatus, Status(kNow)));
  AdmitStatus(&gate, robot.Bytes(kStatus, Status(kNow + kSecond)));
  AdmitStatus(&gate, robot.Bytes(kStatus, Status(kNow - 2 * kSecond)));
  const Admission<robot_status_t> last = AdmitStatus(&gate, robot.Bytes(kStatus, Status(0)));
  ExpectCounters(CountersOf(gate), 3, 2, 1, 2, 1, 3, 0);
  EXPECT_EQ(CountersOf(gate).last_refusal, last.reason);
  EXPECT_EQ(CountersOf(gate).last_accepted_utime, kNow);
  // Another channel counts on its own.
  EXPECT_EQ(gate.inputs().count(kPose), 0u);
  TestPublisher estimator("estimator", 4);
  EXPECT_TRUE(AdmitPose(&gate, estimator.Bytes(kPose, Pose(kNow, kNow))));
  ExpectCounters(CountersOf(gate, kPose), 1, 0, 0, 0, 0, 0, 0);
  ExpectCounters(CountersOf(gate), 3, 2, 1, 2, 1, 3, 0);
}

TEST(BusGateTest, OneStreamMayPublishOnSeveralChannels) {
  // Each channel follows its streams and sequences on its own.
  BusGate gate = Gate();
  MessageSigner estimator(TestBusKey(), "estimator", 5);
  ASSERT_TRUE(AdmitPose(&gate, estimator.Encode(kPose, Pose(kNow, kNow))));
  ASSERT_TRUE(AdmitStatus(&gate, estimator.Encode(kStatus, Status(kNow))));
  ASSERT_TRUE(AdmitPose(&gate, estimator.Encode(kPose, Pose(kNow, kNow))));
  TestPublisher robot("robot", 6);
  ExpectRefused(AdmitStatus(&gate, robot.Bytes(kStatus, Status(kNow))), BusRefusal::kForeign,
                "second publisher 'robot'");
}

TEST(BusGateTest, CountInvalidMovesTheMessageFromAcceptedToInvalid) {
  BusGate gate = Gate();
  TestPublisher robot("robot", 1);
  ASSERT_TRUE(AdmitStatus(&gate, robot.Bytes(kStatus, Status(kNow))));
  ASSERT_TRUE(AdmitStatus(&gate, robot.Bytes(kStatus, Status(kNow))));
  gate.CountInvalid(kStatus, "ROBOT_STATUS: expected 5 joints, received 3");
  ExpectCounters(CountersOf(gate), 1, 0, 0, 0, 0, 0, 1);
  EXPECT_EQ(CountersOf(gate).last_refusal, "ROBOT_STATUS: expected 5 joints, received 3");
  EXPECT_EQ(CountersOf(gate).stream_source, "robot");  // followed for its valid message
  // On a channel with no message yet: listed, counted.
  gate.CountInvalid("OTHER", "OTHER: bad");
  ExpectCounters(CountersOf(gate, "OTHER"), 0, 0, 0, 0, 0, 0, 1);
}

TEST(BusGateTest, AnInvalidMessageDoesNotMakeItsStreamTheFollowedOne) {
  BusGate gate = Gate();
  TestPublisher bad("buggy publisher", 1);
  TestPublisher good("robot", 2);
  ASSERT_TRUE(AdmitStatus(&gate, bad.Bytes(kStatus, Status(kNow))));
  gate.CountInvalid(kStatus, "ROBOT_STATUS: a NaN");
  EXPECT_EQ(CountersOf(gate).stream_source, "");
  // The real publisher is followed at once, not refused as a second publisher.
  const Admission<robot_status_t> admitted =
      AdmitStatus(&gate, good.Bytes(kStatus, Status(kNow + 1)), kNow + 1);
  ASSERT_TRUE(admitted) << admitted.reason;
  EXPECT_EQ(CountersOf(gate).stream_source, "robot");
  ExpectCounters(CountersOf(gate), 1, 0, 0, 0, 0, 0, 1);
  // And a stream of invalid messages does not keep a silent stream live: after the takeover
  // time without a valid message of the followed stream, another takes over.
  TestPublisher restarted("robot restarted", 3);
  for (int64_t t = kNow + 100'000; t < kNow + 1'500'000; t += 100'000) {
    ASSERT_TRUE(AdmitStatus(&gate, good.Bytes(kStatus, Status(t)), t));
    gate.CountInvalid(kStatus, "ROBOT_STATUS: a NaN");
  }
  const int64_t later = kNow + 1 + 1'500'000;
  const Admission<robot_status_t> takeover =
      AdmitStatus(&gate, restarted.Bytes(kStatus, Status(later)), later);
  ASSERT_TRUE(takeover) << takeover.reason;
  EXPECT_EQ(CountersOf(gate).stream_source, "robot restarted");
}

TEST(BusGateTest, ReasonsAndSourcesAreBoundedByTheStringLimit) {
  BusGateOptions options;
  options.limits.max_string_bytes = 40;
  BusGate gate = Gate(options);
  TestPublisher robot(std::string(30, 's'), 1);
  ASSERT_TRUE(AdmitStatus(&gate, robot.Bytes(kStatus, Status(kNow))));
  gate.CountInvalid(kStatus, std::string(1000, 'r'));
  EXPECT_EQ(CountersOf(gate).last_refusal, std::string(40, 'r'));
  ExpectRefused(AdmitStatus(&gate, std::vector<uint8_t>{1}), BusRefusal::kMalformed, "DecodeLcm");
  EXPECT_EQ(CountersOf(gate).last_refusal.size(), 40u);
}

TEST(BusGateTest, RefusalKindsHaveNames) {
  EXPECT_STREQ(ToString(BusRefusal::kNone), "none");
  EXPECT_STREQ(ToString(BusRefusal::kMalformed), "malformed");
  EXPECT_STREQ(ToString(BusRefusal::kUnauthenticated), "unauthenticated");
  EXPECT_STREQ(ToString(BusRefusal::kReplayed), "replayed");
  EXPECT_STREQ(ToString(BusRefusal::kForeign), "foreign");
  EXPECT_STREQ(ToString(BusRefusal::kOutOfWindow), "out_of_window");
  EXPECT_STREQ(ToString(BusRefusal::kInvalid), "invalid");
}

}  // namespace
}  // namespace pbvs
