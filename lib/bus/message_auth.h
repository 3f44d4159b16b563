#pragma once
// Signing and checking the auth_t trailer of a message (lcm_types/auth_t.lcm): the MAC is
// HMAC-SHA256 keyed with the run's bus key over the channel name, one zero byte and every
// encoded byte before the MAC, which is the last kAuthMacBytes of the message. Binding the
// channel means a message captured on one channel cannot be replayed on another.

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bus/bus_key.h"
#include "lcm_bridge/lcm_codec.h"
#include "lcm_bridge/wire_check.h"
#include "pbvs/auth_t.hpp"

namespace pbvs {

using MessageMac = std::array<uint8_t, kAuthMacBytes>;

// The MAC of an encoded message of `size` bytes (its own MAC field, the last 32 bytes, is
// not covered). size must be at least kAuthMacBytes.
MessageMac ComputeMessageMac(const BusKey& key, const std::string& channel, const uint8_t* data,
                             std::size_t size);

// Whether the last 32 bytes of data[0, size) are the MAC of the rest (constant time).
bool MessageMacMatches(const BusKey& key, const std::string& channel, const uint8_t* data,
                       std::size_t size);

// One publisher's stream: fills every outgoing message's auth_t (source, stream id, the
// channel's next sequence number) and seals it with the MAC. Without a key the MAC stays
// zero: receivers refuse such messages and say why.
class MessageSigner {
 public:
  MessageSigner(std::optional<BusKey> key, std::string source, uint64_t stream_id);

  template <typename Message>
  std::vector<uint8_t> Encode(const std::string& channel, Message message) {
    message.auth.source = source_;
    message.auth.stream_id = static_cast<int64_t>(stream_id_);
    message.auth.sequence = ++sequences_[channel];
    std::fill(std::begin(message.auth.mac), std::end(message.auth.mac), uint8_t{0});
    std::vector<uint8_t> bytes = EncodeLcm(message);
    Seal(channel, &bytes);
    return bytes;
  }

  bool has_key() const { return key_.has_value(); }
  const std::string& source() const { return source_; }
  uint64_t stream_id() const { return stream_id_; }

 private:
  void Seal(const std::string& channel, std::vector<uint8_t>* bytes) const;

  std::optional<BusKey> key_;
  std::string source_;
  uint64_t stream_id_;
  std::map<std::string, int64_t> sequences_;
};

}  // namespace pbvs
