#include "config/option_checks.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include "test_support/test_checks.h"

namespace pbvs {
namespace {

TEST(OptionChecksTest, PassesOrSaysWhatWasExpectedAndReceived) {
  RequireOption(true, "anything", "whatever", 0.0);
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [] { RequireOption(false, "controller gain", "a number > 0 1/s", -2.5); },
      {"controller gain: expected a number > 0 1/s, received -2.5"});
}

}  // namespace
}  // namespace pbvs
