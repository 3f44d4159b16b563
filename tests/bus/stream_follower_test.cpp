#include "bus/stream_follower.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;

constexpr double kTakeover = 1.5;
constexpr int64_t kTakeoverUtime = 1'500'000;
constexpr uint64_t kFirst = 0xA;
constexpr uint64_t kSecond = 0xB;

TEST(StreamFollowerTest, TakeoverTimeMustBePositiveAndFinite) {
  for (const double bad : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(StreamFollower{bad}, std::invalid_argument) << bad;
  }
  EXPECT_NO_THROW(StreamFollower{1e-6});
}

TEST(StreamFollowerTest, FollowsTheFirstStreamAndAcceptsIncreasingSequences) {
  StreamFollower follower(kTakeover);
  EXPECT_EQ(follower.followed_source(), "");
  const StreamDecision first = follower.Decide(kFirst, 1, "controller", 0);
  EXPECT_EQ(first.verdict, StreamVerdict::kAccept);
  EXPECT_EQ(first.note, "following 'controller' (stream 000000000000000a)");
  EXPECT_EQ(follower.followed_source(), "controller");
  const StreamDecision second = follower.Decide(kFirst, 2, "controller", 10'000);
  EXPECT_EQ(second.verdict, StreamVerdict::kAccept);
  EXPECT_EQ(second.note, "");  // only a change of stream is worth a note
  // Gaps are fine (lost messages); only order matters.
  EXPECT_EQ(follower.Decide(kFirst, 10, "controller", 20'000).verdict, StreamVerdict::kAccept);
}

TEST(StreamFollowerTest, SameOrLowerSequenceIsReplayed) {
  StreamFollower follower(kTakeover);
  ASSERT_EQ(follower.Decide(kFirst, 5, "controller", 0).verdict, StreamVerdict::kAccept);
  for (const int64_t sequence : {int64_t{5}, int64_t{4}, int64_t{1}, int64_t{0}, int64_t{-1},
                                 std::numeric_limits<int64_t>::min()}) {
    const StreamDecision decision = follower.Decide(kFirst, sequence, "controller", 1000);
    EXPECT_EQ(decision.verdict, StreamVerdict::kReplayed) << sequence;
    EXPECT_TRUE(Contains(decision.reason, "sequence " + std::to_string(sequence)));
    EXPECT_TRUE(Contains(decision.reason, "not after the last accepted 5"));
    EXPECT_TRUE(Contains(decision.reason, "replayed"));
  }
  // The replays did not move the reference.
  EXPECT_EQ(follower.Decide(kFirst, 6, "controller", 2000).verdict, StreamVerdict::kAccept);
}

TEST(StreamFollowerTest, SecondStreamWhileTheFirstIsLiveIsForeign) {
  StreamFollower follower(kTakeover);
  ASSERT_EQ(follower.Decide(kFirst, 1, "controller A", 0).verdict, StreamVerdict::kAccept);
  const StreamDecision decision = follower.Decide(kSecond, 1, "controller B", 500'000);
  EXPECT_EQ(decision.verdict, StreamVerdict::kForeign);
  EXPECT_TRUE(Contains(decision.reason, "second publisher 'controller B' (stream 000000000000000b)"));
  EXPECT_TRUE(Contains(decision.reason, "while following 'controller A' (stream 000000000000000a)"));
  EXPECT_TRUE(Contains(decision.reason, "last heard 0.500 s ago"));
  EXPECT_TRUE(Contains(decision.reason, "after 1.500 s of silence"));
  EXPECT_EQ(follower.followed_source(), "controller A");
  // The first stream carries on.
  EXPECT_EQ(follower.Decide(kFirst, 2, "controller A", 600'000).verdict, StreamVerdict::kAccept);
}

TEST(StreamFollowerTest, AnotherStreamTakesOverAfterTheTakeoverSilence) {
  StreamFollower follower(kTakeover);
  ASSERT_EQ(follower.Decide(kFirst, 1, "old", 1'000'000).verdict, StreamVerdict::kAccept);
  // Silent for 1 us less than the takeover time: still foreign.
  EXPECT_EQ(follower.Decide(kSecond, 1, "new", 1'000'000 + kTakeoverUtime - 1).verdict,
            StreamVerdict::kForeign);
  // The refused attempts do not reset the clock: silent for exactly the takeover time.
  const StreamDecision takeover = follower.Decide(kSecond, 2, "new", 1'000'000 + kTakeoverUtime);
  EXPECT_EQ(takeover.verdict, StreamVerdict::kAccept);
  EXPECT_EQ(takeover.note,
            "now following 'new' (stream 000000000000000b), replacing 'old' (stream "
            "000000000000000a) (silent for 1.500 s)");
  EXPECT_EQ(follower.followed_source(), "new");
  // Now the old stream is the second publisher.
  const StreamDecision old = follower.Decide(kFirst, 2, "old", 1'000'000 + kTakeoverUtime + 1);
  EXPECT_EQ(old.verdict, StreamVerdict::kForeign);
}

TEST(StreamFollowerTest, ReplaysDoNotKeepAStreamLive) {
  // A captured message replayed over and over must not block a restarted publisher.
  StreamFollower follower(kTakeover);
  ASSERT_EQ(follower.Decide(kFirst, 3, "old", 0).verdict, StreamVerdict::kAccept);
  for (int64_t t = 100'000; t < kTakeoverUtime; t += 100'000) {
    EXPECT_EQ(follower.Decide(kFirst, 3, "old", t).verdict, StreamVerdict::kReplayed);
  }
  EXPECT_EQ(follower.Decide(kSecond, 1, "restarted", kTakeoverUtime).verdict,
            StreamVerdict::kAccept);
}

TEST(StreamFollowerTest, AStreamFollowedEarlierStaysProtectedAgainstReplay) {
  StreamFollower follower(kTakeover);
  ASSERT_EQ(follower.Decide(kFirst, 10, "old", 0).verdict, StreamVerdict::kAccept);
  ASSERT_EQ(follower.Decide(kSecond, 1, "new", kTakeoverUtime).verdict, StreamVerdict::kAccept);
  // The new stream goes silent too; the old one's captured messages are still replays.
  const int64_t later = 4 * kTakeoverUtime;
  const StreamDecision replay = follower.Decide(kFirst, 10, "old", later);
  EXPECT_EQ(replay.verdict, StreamVerdict::kReplayed);
  EXPECT_TRUE(Contains(replay.reason, "of the earlier stream 'old'"));
  EXPECT_TRUE(Contains(replay.reason, "not after its last accepted 10"));
  EXPECT_EQ(follower.Decide(kFirst, 9, "old", later).verdict, StreamVerdict::kReplayed);
  EXPECT_EQ(follower.followed_source(), "new");
  // The old publisher resumes (it was stopped, not restarted): followed again, and its earlier
  // entry is not kept twice (its replays are judged against the followed stream).
  const StreamDecision back = follower.Decide(kFirst, 11, "old", later);
  EXPECT_EQ(back.verdict, StreamVerdict::kAccept);
  EXPECT_TRUE(Contains(back.note, "now following 'old'"));
  EXPECT_EQ(follower.Decide(kFirst, 11, "old", later + 1).verdict, StreamVerdict::kReplayed);
  // And the stream it replaced is now the earlier one.
  EXPECT_EQ(follower.Decide(kSecond, 1, "new", later + 5 * kTakeoverUtime).verdict,
            StreamVerdict::kReplayed);
}

TEST(StreamFollowerTest, ManyRestartsKeepTheRecentStreamsReplayProtected) {
  StreamFollower follower(kTakeover);
  int64_t now = 0;
  constexpr int kStreams = 17;  // the one followed and the 16 before it
  for (uint64_t id = 1; id <= kStreams; ++id) {
    ASSERT_EQ(follower.Decide(id, 100, "publisher " + std::to_string(id), now).verdict,
              StreamVerdict::kAccept);
    now += kTakeoverUtime;
  }
  for (uint64_t id = 1; id < kStreams; ++id) {
    EXPECT_EQ(follower.Decide(id, 100, "publisher", now).verdict, StreamVerdict::kReplayed) << id;
  }
}

TEST(StreamFollowerTest, SequenceOfANewStreamIsItsFirstReference) {
  StreamFollower follower(kTakeover);
  // A stream need not start at 1 (e.g. the receiver started late).
  ASSERT_EQ(follower.Decide(kFirst, 1000, "late", 0).verdict, StreamVerdict::kAccept);
  EXPECT_EQ(follower.Decide(kFirst, 999, "late", 1).verdict, StreamVerdict::kReplayed);
  EXPECT_EQ(follower.Decide(kFirst, 1001, "late", 2).verdict, StreamVerdict::kAccept);
}

// RevertLast: the receiver refused the values of the message just accepted.
TEST(StreamFollowerTest, RevertingTheFirstMessageFollowsNothing) {
  StreamFollower follower(kTakeover);
  ASSERT_EQ(follower.Decide(kFirst, 1, "buggy", 0).verdict, StreamVerdict::kAccept);
  follower.RevertLast();
  EXPECT_EQ(follower.followed_source(), "");
  // Another stream is followed at once, not refused as a second publisher.
  const StreamDecision decision = follower.Decide(kSecond, 1, "robot", 1);
  EXPECT_EQ(decision.verdict, StreamVerdict::kAccept);
  EXPECT_EQ(decision.note, "following 'robot' (stream 000000000000000b)");
}

TEST(StreamFollowerTest, RevertingAMessageOfTheFollowedStreamUndoesItsSequenceAndTime) {
  StreamFollower follower(kTakeover);
  ASSERT_EQ(follower.Decide(kFirst, 1, "robot", 0).verdict, StreamVerdict::kAccept);
  ASSERT_EQ(follower.Decide(kFirst, 2, "robot", 1'000'000).verdict, StreamVerdict::kAccept);
  follower.RevertLast();
  EXPECT_EQ(follower.followed_source(), "robot");
  // Its sequence is not consumed...
  EXPECT_EQ(follower.Decide(kFirst, 2, "robot", 1'000'000).verdict, StreamVerdict::kAccept);
  follower.RevertLast();
  // ...and it did not keep the stream live: silent since 0, so another takes over at 1.5 s.
  EXPECT_EQ(follower.Decide(kSecond, 1, "other", kTakeoverUtime).verdict, StreamVerdict::kAccept);
}

TEST(StreamFollowerTest, RevertingATakeoverRestoresTheStreamsBefore) {
  StreamFollower follower(kTakeover);
  ASSERT_EQ(follower.Decide(kFirst, 10, "A", 0).verdict, StreamVerdict::kAccept);
  ASSERT_EQ(follower.Decide(kSecond, 1, "B", kTakeoverUtime).verdict, StreamVerdict::kAccept);
  // A comes back (it was stopped) with an invalid message: undone, B stays followed and A's
  // earlier messages stay replays.
  ASSERT_EQ(follower.Decide(kFirst, 11, "A", 3 * kTakeoverUtime).verdict, StreamVerdict::kAccept);
  follower.RevertLast();
  EXPECT_EQ(follower.followed_source(), "B");
  EXPECT_EQ(follower.Decide(kFirst, 10, "A", 3 * kTakeoverUtime).verdict,
            StreamVerdict::kReplayed);
  // B was silent since 1.5 s, so A's next valid message takes over.
  EXPECT_EQ(follower.Decide(kFirst, 12, "A", 3 * kTakeoverUtime).verdict, StreamVerdict::kAccept);
  EXPECT_EQ(follower.followed_source(), "A");
}

TEST(StreamFollowerTest, RevertLastUndoesOnlyTheLastAcceptAndOnlyOnce) {
  StreamFollower follower(kTakeover);
  ASSERT_EQ(follower.Decide(kFirst, 1, "A", 0).verdict, StreamVerdict::kAccept);
  ASSERT_EQ(follower.Decide(kFirst, 2, "A", 10).verdict, StreamVerdict::kAccept);
  follower.RevertLast();
  follower.RevertLast();  // a no-op: sequence 1 stays accepted
  EXPECT_EQ(follower.Decide(kFirst, 1, "A", 20).verdict, StreamVerdict::kReplayed);
  // After a refusal there is nothing to undo: the earlier accept stands.
  ASSERT_EQ(follower.Decide(kFirst, 2, "A", 30).verdict, StreamVerdict::kAccept);
  ASSERT_EQ(follower.Decide(kSecond, 1, "B", 40).verdict, StreamVerdict::kForeign);
  follower.RevertLast();
  EXPECT_EQ(follower.Decide(kFirst, 2, "A", 50).verdict, StreamVerdict::kReplayed);
  EXPECT_EQ(follower.followed_source(), "A");
}

TEST(StreamFollowerTest, DescribesStreamsAndDurations) {
  EXPECT_EQ(DescribeStream(0xff, "pbvs_tracker pid 3"), "'pbvs_tracker pid 3' (stream 00000000000000ff)");
  EXPECT_EQ(DescribeStream(0xfedcba9876543210ULL, ""), "'(no source)' (stream fedcba9876543210)");
  EXPECT_EQ(FormatUtimeSeconds(1'250'000), "1.250 s");
  EXPECT_EQ(FormatUtimeSeconds(0), "0.000 s");
  EXPECT_EQ(FormatUtimeSeconds(-2'000'000), "-2.000 s");
}

}  // namespace
}  // namespace pbvs
