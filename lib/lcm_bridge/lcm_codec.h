#pragma once
// Encoding of lcm-gen messages to bytes and back, for log replay, tests and anything else
// that handles raw buffers rather than going through lcm::LCM::publish / subscribe.
// Works with any lcm-gen C++ type (encode / decode / getEncodedSize / getTypeName).

#include <cstddef>
#include <cstdint>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "lcm_bridge/wire_check.h"

namespace pbvs {

// The message's wire bytes (fingerprint included). The message's arrays must match their
// size fields (the translators' ToLcm guarantees it). Throws std::invalid_argument if
// encoding fails.
template <typename Message>
std::vector<uint8_t> EncodeLcm(const Message& message) {
  const int size = message.getEncodedSize();
  std::vector<uint8_t> bytes(static_cast<std::size_t>(size));
  const int written = message.encode(bytes.data(), 0, size);
  if (written != size) {
    throw std::invalid_argument(std::string("EncodeLcm<") + Message::getTypeName() +
                                ">: expected to write " + std::to_string(size) +
                                " bytes, received " + std::to_string(written));
  }
  return bytes;
}

// Decodes exactly `size` bytes as a Message. Throws std::invalid_argument if they are not
// one whole Message within `limits` (wrong type fingerprint, truncated, trailing bytes, an
// array count or string length the bytes do not hold or the limits refuse): CheckWire
// (wire_check.h) walks the bytes first, so the generated decoder never allocates more than
// the buffer holds.
template <typename Message>
Message DecodeLcm(const void* data, std::size_t size, const WireLimits& limits = WireLimits()) {
  const std::string where = std::string("DecodeLcm<") + Message::getTypeName() + ">";
  if (size > static_cast<std::size_t>(INT32_MAX)) {
    throw std::invalid_argument(where + ": expected at most 2^31 - 1 bytes, received " +
                                std::to_string(size));
  }
  try {
    CheckWire<Message>(data, size, limits);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
  Message message;
  int decoded = -1;
  try {
    decoded = message.decode(data, 0, static_cast<int>(size));
  } catch (const std::length_error&) {  // negative array size field: resize() refuses it
    decoded = -1;
  } catch (const std::bad_alloc&) {  // corrupt, enormous array size field
    decoded = -1;
  }
  if (decoded < 0) {
    throw std::invalid_argument(where + ": expected the bytes of one encoded " +
                                Message::getTypeName() + ", received " + std::to_string(size) +
                                " bytes that do not decode (wrong type or truncated)");
  }
  if (static_cast<std::size_t>(decoded) != size) {
    throw std::invalid_argument(where + ": expected " + std::to_string(decoded) +
                                " bytes, received " + std::to_string(size) +
                                " (trailing bytes after the message)");
  }
  return message;
}

template <typename Message>
Message DecodeLcm(const std::vector<uint8_t>& bytes, const WireLimits& limits = WireLimits()) {
  return DecodeLcm<Message>(bytes.data(), bytes.size(), limits);
}

}  // namespace pbvs
