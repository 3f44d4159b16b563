#pragma once
// Which publisher a receiver listens to on one channel (docs/DESIGN.md, "Authentication"):
// the first authentic stream it hears, for as long as that stream stays live. An authentic
// message from another stream while the followed one is live is a second publisher and is
// refused; once the followed stream has been silent for takeover_s, the next stream heard is
// followed instead (a restarted process). Within a stream, a message whose sequence number is
// not after the last accepted one is a replay (or reordered) and is refused, also for streams
// followed earlier, so captured messages of a publisher that stopped stay refused. Call it
// only for messages whose MAC verified: the stream id and sequence are then authentic.
// A message whose values the receiver then refuses is undone (RevertLast): an authentic but
// invalid message neither makes its stream the followed one nor keeps it live, so no stream
// of invalid messages can lock out the real publisher.

#include <cstdint>
#include <deque>
#include <optional>
#include <string>

namespace pbvs {

enum class StreamVerdict { kAccept, kReplayed, kForeign };

struct StreamDecision {
  StreamVerdict verdict = StreamVerdict::kAccept;
  std::string reason;  // why refused
  std::string note;    // set when the receiver starts following a stream (worth a log line)
};

class StreamFollower {
 public:
  // takeover_s > 0: how long the followed stream must be silent before another replaces it.
  explicit StreamFollower(double takeover_s);

  StreamDecision Decide(uint64_t stream_id, int64_t sequence, const std::string& source,
                        int64_t now_utime);

  // Undoes the last kAccept decision (once): the receiver refused that message's values.
  void RevertLast();

  // The followed stream's source ("" before the first).
  std::string followed_source() const;

 private:
  struct Stream {
    uint64_t id = 0;
    int64_t last_sequence = 0;
    int64_t last_utime = 0;  // receiver clock of its last accepted message
    std::string source;
  };
  // The state before the last accepted decision.
  struct Undo {
    std::optional<Stream> followed;
    bool adopted = false;         // the decision followed a new stream; then also:
    std::deque<Stream> retired;
  };
  // Streams followed earlier, newest first, at most kMaxRetired.
  static constexpr std::size_t kMaxRetired = 16;

  int64_t takeover_utime_;
  std::optional<Stream> followed_;
  std::deque<Stream> retired_;
  std::optional<Undo> undo_;
};

std::string DescribeStream(uint64_t stream_id, const std::string& source);

// A duration in us as seconds for a log line: "1.250 s".
std::string FormatUtimeSeconds(int64_t utime);

}  // namespace pbvs
