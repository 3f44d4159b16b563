#pragma once
// Helpers for the translator tests: a byte-level round trip through the LCM wire format
// (no network) and a check that a call is rejected with an "expected X, received Y" message.

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "lcm_bridge/lcm_codec.h"

namespace pbvs {
namespace test {

// message -> encode() -> bytes -> decode(): what a subscriber on the bus would receive.
template <typename Message>
Message EncodeDecode(const Message& message) {
  return DecodeLcm<Message>(EncodeLcm(message));
}

// `call` must throw std::invalid_argument whose what() says "expected" and mentions
// `must_mention` (usually the offending field), so the user can tell what to fix.
template <typename Call>
void ExpectRejected(Call&& call, const std::string& must_mention) {
  try {
    call();
    ADD_FAILURE() << "expected std::invalid_argument mentioning '" << must_mention
                  << "', but nothing was thrown";
  } catch (const std::invalid_argument& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("expected"), std::string::npos) << what;
    EXPECT_NE(what.find(must_mention), std::string::npos) << what;
  }
}

}  // namespace test
}  // namespace pbvs

// EXPECT_REJECTED(FromLcm(message), "robot_status_t.position"): the statement must throw
// std::invalid_argument with "expected" and the given text in its message.
#define EXPECT_REJECTED(statement, must_mention)                                   \
  do {                                                                             \
    SCOPED_TRACE(#statement);                                                      \
    ::pbvs::test::ExpectRejected([&] { (void)(statement); }, (must_mention));      \
  } while (false)
