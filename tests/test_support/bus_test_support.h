#pragma once
// A bus key, endpoints and a signing publisher for tests of the bus adapters: messages made
// here pass a gate built with TestBusKey(), as the run's processes' messages do.

#include <cstdint>
#include <string>
#include <vector>

#include "bus/bus_endpoint.h"
#include "bus/bus_key.h"
#include "bus/message_auth.h"

namespace pbvs {
namespace test {

inline BusKey TestBusKey() {
  BusKey key;
  for (std::size_t i = 0; i < key.bytes.size(); ++i) key.bytes[i] = static_cast<uint8_t>(i + 1);
  return key;
}

inline BusKey OtherBusKey() {
  BusKey key;
  key.bytes.fill(0xA5);
  return key;
}

// An endpoint with the test key, a fixed stream id and the clock starting at 0.
inline BusEndpoint TestEndpoint(const std::string& process, BusGateOptions options = {}) {
  return BusEndpoint({process, 1, options, 1.0, /*stream_id=*/0x7e57}, TestBusKey(), "", 0);
}

// A publisher of signed messages on any channel (another process of the run).
class TestPublisher {
 public:
  explicit TestPublisher(const std::string& source = "test publisher", uint64_t stream_id = 99,
                         std::optional<BusKey> key = TestBusKey())
      : signer_(key, source, stream_id) {}
  template <typename Message>
  std::vector<uint8_t> Bytes(const std::string& channel, const Message& message) {
    return signer_.Encode(channel, message);
  }

 private:
  MessageSigner signer_;
};

// The events on `channel` only (drops PBVS_HEALTH and the rest).
inline std::vector<BusEvent> OnChannel(const std::vector<BusEvent>& events,
                                       const std::string& channel) {
  std::vector<BusEvent> kept;
  for (const BusEvent& event : events) {
    if (event.channel == channel) kept.push_back(event);
  }
  return kept;
}

inline std::vector<BusEvent> WithoutHealth(const std::vector<BusEvent>& events) {
  std::vector<BusEvent> kept;
  for (const BusEvent& event : events) {
    if (event.channel != "PBVS_HEALTH") kept.push_back(event);
  }
  return kept;
}

}  // namespace test
}  // namespace pbvs
