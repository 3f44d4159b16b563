#include "bus/bus_gate.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "bus/message_auth.h"

namespace pbvs {
namespace {

int64_t Utime(double seconds) { return static_cast<int64_t>(std::llround(seconds * 1e6)); }

// a - b, saturated at the int64 limits: a stamp is the sender's and may be any int64, and a
// signed overflow would turn a stamp far behind into one far ahead (and is undefined).
int64_t Difference(int64_t a, int64_t b) {
  if (b > 0 && a < std::numeric_limits<int64_t>::min() + b) {
    return std::numeric_limits<int64_t>::min();
  }
  if (b < 0 && a > std::numeric_limits<int64_t>::max() + b) {
    return std::numeric_limits<int64_t>::max();
  }
  return a - b;
}

void CheckSeconds(const char* name, double value, double min, double max) {
  if (!(value > min && value <= max)) {
    std::ostringstream out;
    out << name << ": expected a time in (" << min << ", " << max << "] s, received " << value;
    throw std::invalid_argument(out.str());
  }
}

}  // namespace

const char* ToString(BusRefusal refusal) {
  switch (refusal) {
    case BusRefusal::kNone: return "none";
    case BusRefusal::kMalformed: return "malformed";
    case BusRefusal::kUnauthenticated: return "unauthenticated";
    case BusRefusal::kReplayed: return "replayed";
    case BusRefusal::kForeign: return "foreign";
    case BusRefusal::kOutOfWindow: return "out_of_window";
    case BusRefusal::kInvalid: return "invalid";
  }
  return "unknown";
}

void StampWindow::Validate() const {
  CheckSeconds("time_window.max_future_s", max_future_s, 0.0, 60.0);
  CheckSeconds("time_window.max_age_s", max_age_s, 0.0, 3600.0);
}

void BusGateOptions::Validate() const {
  limits.Validate();
  window.Validate();
  CheckSeconds("stream_takeover_s", stream_takeover_s, 0.0, 3600.0);
}

BusGate::BusGate(BusGateOptions options, std::optional<BusKey> key, std::string no_key_reason)
    : options_(std::move(options)), key_(std::move(key)), no_key_reason_(std::move(no_key_reason)) {
  options_.Validate();
  if (no_key_reason_.empty()) no_key_reason_ = "no bus key";
}

void BusGate::Watch(const std::string& channel) { inputs_[channel]; }

StreamFollower& BusGate::FollowerOf(const std::string& channel) {
  auto it = followers_.find(channel);
  if (it == followers_.end()) {
    it = followers_.emplace(channel, StreamFollower(options_.stream_takeover_s)).first;
  }
  return it->second;
}

void BusGate::CountInvalid(const std::string& channel, const std::string& reason) {
  // The message Admit just let through: it moves from accepted to invalid, and its stream
  // decision is undone (stream_follower.h), so invalid messages never make a stream followed.
  BusInputCounters& c = inputs_[channel];
  if (c.accepted > 0) --c.accepted;
  const auto follower = followers_.find(channel);
  if (follower != followers_.end()) {
    follower->second.RevertLast();
    c.stream_source = follower->second.followed_source().substr(
        0, static_cast<std::size_t>(options_.limits.max_string_bytes));
  }
  Count(channel, BusRefusal::kInvalid, reason);
}

void BusGate::Count(const std::string& channel, BusRefusal refusal, const std::string& reason) {
  BusInputCounters& c = inputs_[channel];
  switch (refusal) {
    case BusRefusal::kNone: ++c.accepted; return;
    case BusRefusal::kMalformed: ++c.malformed; break;
    case BusRefusal::kUnauthenticated: ++c.unauthenticated; break;
    case BusRefusal::kReplayed: ++c.replayed; break;
    case BusRefusal::kForeign: ++c.foreign; break;
    case BusRefusal::kOutOfWindow: ++c.out_of_window; break;
    case BusRefusal::kInvalid: ++c.invalid; break;
  }
  // Bounded: a reason quotes at most a few fields of the message.
  c.last_refusal = reason.substr(0, static_cast<std::size_t>(options_.limits.max_string_bytes));
}

BusRefusal BusGate::Check(const std::string& channel, const uint8_t* data, std::size_t size,
                          uint64_t stream_id, int64_t sequence, const std::string& source,
                          int64_t utime, std::optional<int64_t> publish_utime,
                          int64_t now_utime, std::string* reason, std::string* note) {
  if (options_.require_authentication) {
    if (!key_) {
      *reason = no_key_reason_ + ": cannot authenticate a message from " +
                DescribeStream(stream_id, source);
      return BusRefusal::kUnauthenticated;
    }
    if (!MessageMacMatches(*key_, channel, data, size)) {
      *reason = "the MAC of a message from " + DescribeStream(stream_id, source) +
                " does not verify: not signed with this run's bus key (no key, another run's, "
                "or altered)";
      return BusRefusal::kUnauthenticated;
    }
  }
  const int64_t sent = publish_utime.value_or(utime);
  const int64_t future = Utime(options_.window.max_future_s);
  const int64_t age = Utime(options_.window.max_age_s);
  const char* sent_name = publish_utime ? "publish_utime" : "utime";
  if (Difference(sent, now_utime) > future) {
    *reason = std::string(sent_name) + " " + FormatUtimeSeconds(Difference(sent, now_utime)) +
              " ahead of this receiver's clock (window +" + FormatUtimeSeconds(future) + ")";
    return BusRefusal::kOutOfWindow;
  }
  if (Difference(now_utime, sent) > age) {
    *reason = std::string(sent_name) + " " + FormatUtimeSeconds(Difference(now_utime, sent)) +
              " behind this receiver's clock (window -" + FormatUtimeSeconds(age) + ")";
    return BusRefusal::kOutOfWindow;
  }
  if (publish_utime && Difference(utime, now_utime) > future) {
    *reason = "utime " + FormatUtimeSeconds(Difference(utime, now_utime)) +
              " ahead of this receiver's clock (window +" + FormatUtimeSeconds(future) + ")";
    return BusRefusal::kOutOfWindow;
  }
  if (options_.require_authentication) {
    const StreamDecision decision = FollowerOf(channel).Decide(stream_id, sequence, source, now_utime);
    if (decision.verdict == StreamVerdict::kReplayed) {
      *reason = decision.reason;
      return BusRefusal::kReplayed;
    }
    if (decision.verdict == StreamVerdict::kForeign) {
      *reason = decision.reason;
      return BusRefusal::kForeign;
    }
    *note = decision.note;
  }
  BusInputCounters& c = inputs_[channel];
  ++c.accepted;
  c.last_accepted_utime = now_utime;
  if (!note->empty() || c.stream_source.empty()) {
    c.stream_source = source.substr(0, static_cast<std::size_t>(options_.limits.max_string_bytes));
  }
  return BusRefusal::kNone;
}

}  // namespace pbvs
