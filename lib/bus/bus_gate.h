#pragma once
// Everything a process does to a message before its logic sees it (docs/DESIGN.md, "The bus
// is hostile"), in this order:
//  1. size and counts: CheckWire (lcm_bridge/wire_check.h) against the receiver's limits,
//     then the generated decoder, which can then allocate no more than the buffer holds;
//  2. authentication: the auth_t MAC with the run's key (bus/message_auth.h); without a key
//     every message is refused, saying so;
//  3. stamps: the time the message was sent (publish_utime where the type has one, else
//     utime) within [now - max_age_s, now + max_future_s] of the receiver's clock, and no
//     utime beyond now + max_future_s, so an absurd stamp never becomes the reference later
//     messages are ordered against;
//  4. the stream: one publisher per channel, sequence numbers increasing
//     (bus/stream_follower.h).
// A refused message is counted by kind with the reason of the latest (BusInputCounters,
// published on PBVS_HEALTH) and never reaches the logic. Free of LCM's transport and of the
// clock: now_utime is the caller's (the wall clock live, the log's timestamps offline).

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "bus/bus_key.h"
#include "bus/stream_follower.h"
#include "lcm_bridge/field_checks.h"
#include "lcm_bridge/lcm_codec.h"
#include "lcm_bridge/wire_check.h"

namespace pbvs {

struct StampWindow {
  // s a stamp may be ahead of the receiver's clock: the clock offset between two hosts
  // (one host: 0; NTP on a LAN: a few ms) with a wide margin.
  double max_future_s = 0.1;
  // s a message may be old when it arrives: far beyond any transport or processing delay of
  // the loop (tens of ms), far below the time an old capture stays replayable.
  double max_age_s = 1.0;
  void Validate() const;
};

struct BusGateOptions {
  WireLimits limits;
  StampWindow window;
  // false only for tools that read what others publish (viewer, offline evaluation without
  // the run's key); every process of the loop requires it.
  bool require_authentication = true;
  // s the followed stream of a channel must be silent before another may replace it: longer
  // than any stall the loop rides through (SIGSTOP of 1 s), shorter than a restart.
  double stream_takeover_s = 1.5;
  void Validate() const;
};

enum class BusRefusal {
  kNone,
  kMalformed,        // size, counts, limits, decoder
  kUnauthenticated,  // MAC does not verify, or no key to verify it
  kReplayed,         // sequence not after the stream's last
  kForeign,          // a second publisher
  kOutOfWindow,      // stamp outside the time window
  kInvalid,          // the translator or the logic refused its values
};
const char* ToString(BusRefusal refusal);

// What one process did with one channel's messages (bus_input_t).
struct BusInputCounters {
  int64_t accepted = 0;
  int64_t malformed = 0;
  int64_t unauthenticated = 0;
  int64_t replayed = 0;
  int64_t foreign = 0;
  int64_t out_of_window = 0;
  int64_t invalid = 0;
  int64_t last_accepted_utime = 0;  // us, receiver clock; 0 if none
  std::string stream_source;        // the followed stream's source
  std::string last_refusal;         // the latest refused message's reason
  int64_t refused() const {
    return malformed + unauthenticated + replayed + foreign + out_of_window + invalid;
  }
};

template <typename Message>
struct Admission {
  std::optional<Message> message;  // set if admitted
  BusRefusal refusal = BusRefusal::kNone;
  std::string reason;  // why refused ("<CHANNEL>: ...")
  std::string note;    // a change worth one log line (a stream followed), may be empty
  explicit operator bool() const { return message.has_value(); }
};

class BusGate {
 public:
  // key: the run's bus key, or nullopt (then no_key_reason says why, e.g. "no bus key:
  // PBVS_BUS_KEY_FILE is not set"). Throws std::invalid_argument for invalid options.
  BusGate(BusGateOptions options, std::optional<BusKey> key, std::string no_key_reason = "");

  template <typename Message>
  Admission<Message> Admit(const std::string& channel, const void* data, std::size_t size,
                           int64_t now_utime);

  // The translator or the logic refused the message Admit just let through (call it before
  // the next Admit on the channel): counted invalid instead of accepted, and its stream
  // decision undone.
  void CountInvalid(const std::string& channel, const std::string& reason);
  // Lists a channel (zero counts) before its first message, for PBVS_HEALTH.
  void Watch(const std::string& channel);

  const std::map<std::string, BusInputCounters>& inputs() const { return inputs_; }
  const BusGateOptions& options() const { return options_; }
  bool has_key() const { return key_.has_value(); }
  const std::string& no_key_reason() const { return no_key_reason_; }

 private:
  template <typename Message>
  Admission<Message> Refuse(const std::string& channel, BusRefusal refusal,
                            const std::string& reason);
  // Steps 2 to 4 on a decoded message's fields; kNone if it passes (then counted accepted).
  BusRefusal Check(const std::string& channel, const uint8_t* data, std::size_t size,
                   uint64_t stream_id, int64_t sequence, const std::string& source,
                   int64_t utime, std::optional<int64_t> publish_utime, int64_t now_utime,
                   std::string* reason, std::string* note);
  void Count(const std::string& channel, BusRefusal refusal, const std::string& reason);
  StreamFollower& FollowerOf(const std::string& channel);

  BusGateOptions options_;
  std::optional<BusKey> key_;
  std::string no_key_reason_;
  std::map<std::string, BusInputCounters> inputs_;
  std::map<std::string, StreamFollower> followers_;
};

namespace bus_gate_internal {
template <typename T, typename = void>
struct HasPublishUtime : std::false_type {};
template <typename T>
struct HasPublishUtime<T, std::void_t<decltype(std::declval<T>().publish_utime)>>
    : std::true_type {};
}  // namespace bus_gate_internal

template <typename Message>
Admission<Message> BusGate::Refuse(const std::string& channel, BusRefusal refusal,
                                   const std::string& reason) {
  Admission<Message> admission;
  admission.refusal = refusal;
  admission.reason = channel + ": " + reason;
  Count(channel, refusal, admission.reason);
  return admission;
}

template <typename Message>
Admission<Message> BusGate::Admit(const std::string& channel, const void* data,
                                  std::size_t size, int64_t now_utime) {
  Message message;
  try {
    message = DecodeLcm<Message>(data, size, options_.limits);
  } catch (const std::invalid_argument& e) {
    return Refuse<Message>(channel, BusRefusal::kMalformed, e.what());
  }
  // The source is the sender's text: it reaches logs, PBVS_HEALTH and ROBOT_STATUS, so no
  // control byte of it goes further (the MAC is checked on the bytes as sent).
  message.auth.source = LcmText(message.auth.source,
                                static_cast<std::size_t>(options_.limits.max_string_bytes));
  std::optional<int64_t> publish_utime;
  if constexpr (bus_gate_internal::HasPublishUtime<Message>::value) {
    publish_utime = message.publish_utime;
  }
  std::string reason;
  std::string note;
  const BusRefusal refusal =
      Check(channel, static_cast<const uint8_t*>(data), size,
            static_cast<uint64_t>(message.auth.stream_id), message.auth.sequence,
            message.auth.source, message.utime, publish_utime, now_utime, &reason, &note);
  if (refusal != BusRefusal::kNone) return Refuse<Message>(channel, refusal, reason);
  Admission<Message> admission;
  admission.message = std::move(message);
  if (!note.empty()) admission.note = channel + ": " + note;
  return admission;
}

}  // namespace pbvs
