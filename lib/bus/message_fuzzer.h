#pragma once
// Hostile messages for the fault suite (app/fuzz_main.cpp, tests/integration/fault_*.sh):
// mutations of a valid encoded message of a channel's type, aimed by the layout CheckWire
// walks (lcm_bridge/wire_check.h) at the parts a decoder trusts: array counts and string
// lengths (huge, negative, beyond the limits, with the payload cut short: the 44-byte
// message that once made a process allocate 2 GB), the type fingerprint, the length
// (truncated, trailing bytes), the doubles (NaN, infinities) and the time stamps (an hour
// ahead or behind, the extremes of int64), plus random bytes and bit flips.
//
// With a key, the mutations that keep the layout intact (non-finite values, absurd stamps)
// are sealed with a valid MAC, as a buggy process of the run would send them, so they get
// past authentication and reach the time window and the translators. Only values that no
// receiver may act on are sealed (NaN, infinities, stamps outside any window): a sealed
// message is never a plausible command. Everything else keeps a MAC that does not match.

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "bus/bus_key.h"
#include "bus/message_auth.h"
#include "lcm_bridge/wire_check.h"

namespace pbvs {

enum class FuzzKind {
  kRandomBytes,     // random length and bytes, sometimes behind the right fingerprint
  kWrongType,       // another message type's fingerprint
  kTruncated,       // cut short anywhere
  kTrailing,        // bytes after the message
  kHugeCount,       // a count 2^28, 2^31 - 1, or just above the limit; often cut short too
  kNegativeCount,   // a count -1, -2^28 or INT32_MIN
  kBadString,       // a string length 0, negative, huge, or past the end
  kNonFinite,       // doubles NaN or +-infinity (sealed with a key)
  kAbsurdStamp,     // every stamp an hour ahead or behind, or an int64 extreme (sealed)
  kBitFlips,        // 1 to 8 random bits flipped
};
inline constexpr int kNumFuzzKinds = 10;
const char* ToString(FuzzKind kind);

// A well-formed message of one channel's type (stamped now, plausible values, auth_t filled
// by signer but its MAC zeroed, so that no unsealed mutation can be authentic) and where its
// fields are.
struct WireTemplate {
  std::string channel;
  std::vector<uint8_t> bytes;
  WireLayout layout;
};

// The channels MakeWireTemplate knows: every channel a pbvs process subscribes to, and the
// rest of the bus contract.
const std::vector<std::string>& FuzzableChannels();

// Throws std::invalid_argument naming the channel if it is not one of FuzzableChannels().
WireTemplate MakeWireTemplate(const std::string& channel, int64_t now_utime,
                              MessageSigner* signer);

struct FuzzedMessage {
  FuzzKind kind = FuzzKind::kRandomBytes;
  std::vector<uint8_t> bytes;
  bool sealed = false;  // carries a valid MAC
  std::string what;     // e.g. "robot_command_t.num_joints = 268435456, cut at 44 bytes"
};

class MessageFuzzer {
 public:
  // key: seals the layout-keeping mutations (see above); nullopt: nothing is sealed.
  MessageFuzzer(uint64_t seed, std::optional<BusKey> key);

  // A mutation of a random kind.
  FuzzedMessage Next(const WireTemplate& valid);
  // A mutation of the given kind (a kind the template has no field for, e.g. kBadString on a
  // type without strings, falls back to kTruncated).
  FuzzedMessage Make(FuzzKind kind, const WireTemplate& valid);

 private:
  std::size_t Uniform(std::size_t n);  // 0..n-1, n >= 1
  const WireField* Pick(const WireTemplate& valid, WireField::Kind kind);
  void Seal(const std::string& channel, FuzzedMessage* message) const;

  std::mt19937_64 random_;
  std::optional<BusKey> key_;
};

}  // namespace pbvs
