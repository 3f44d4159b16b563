#include "lcm_bridge/field_checks.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "lcm_bridge/lcm_test_helpers.h"

namespace pbvs {
namespace lcm_bridge_internal {
namespace {

std::string MessageOf(void (*call)()) {
  try {
    call();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "(nothing thrown)";
}

TEST(LcmFieldChecksTest, MessagesSayWhereWhatWasExpectedAndWhatArrived) {
  EXPECT_EQ(MessageOf([] { CheckFinite("m.x", std::nan("")); }),
            "m.x: expected a finite number, received nan");
  EXPECT_EQ(MessageOf([] { CheckArraySize("m.a", 4, 5, "n"); }),
            "m.a: expected 5 entries (n = 5), received 4");
  EXPECT_EQ(MessageOf([] { CheckNonNegative("m.count", -3); }),
            "m.count: expected a value >= 0, received -3");
  EXPECT_EQ(MessageOf([] { CheckEnumValue("m.mode", 7, {"A", "B"}); }),
            "m.mode: expected one of A (0), B (1), received 7");
  EXPECT_EQ(MessageOf([] { CheckUniqueLabels("m.labels", {3, 4, 3}); }),
            "m.labels[2]: expected unique labels, received label 3 again (first at m.labels[0])");
}

TEST(LcmFieldChecksTest, ArrayChecksNameTheFirstBadIndex) {
  const double values[] = {1.0, -2.0, std::numeric_limits<double>::infinity()};
  EXPECT_NO_THROW(CheckFiniteArray("m.v", values, 2));
  EXPECT_REJECTED(CheckFiniteArray("m.v", values, 3), "m.v[2]: expected a finite number");
  EXPECT_REJECTED(CheckFiniteArray("m.v", values, 2, /* non_negative = */ true),
                  "m.v[1]: expected a number >= 0, received -2");
  EXPECT_REJECTED(CheckRowsOfThree("m.rows", {{1.0, 2.0, 3.0}, {1.0}}),
                  "m.rows[1]: expected 3 entries, received 1");
  EXPECT_NO_THROW(CheckEnumValue("m.mode", 1, {"A", "B"}));
  EXPECT_NO_THROW(CheckUniqueLabels("m.labels", {}));
}

TEST(LcmFieldChecksTest, PoseFieldsRoundTripAndRejectNonRotations) {
  const double p[3] = {0.1, -0.2, 0.3};
  const double rpy[3] = {0.5, -0.4, 2.0};
  const Pose X = PoseFromFields("m.p", p, "m.rpy", rpy);
  double p_back[3], rpy_back[3];
  PoseToFields("X", X, p_back, rpy_back);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(p_back[i], p[i]);
    EXPECT_NEAR(rpy_back[i], rpy[i], 1e-14);
  }
  const double bad_rpy[3] = {0.0, std::nan(""), 0.0};
  EXPECT_REJECTED(PoseFromFields("m.p", p, "m.rpy", bad_rpy), "m.rpy[1]: expected a finite");
  Pose scaled = X;
  scaled.linear() *= 2.0;
  EXPECT_REJECTED(PoseToFields("X", scaled, p_back, rpy_back), "X: expected a rotation matrix");
}

}  // namespace
}  // namespace lcm_bridge_internal
}  // namespace pbvs

namespace pbvs {
namespace {

TEST(LcmTextTest, ControlBytesBecomeQuestionMarksAndTheTextIsCut) {
  EXPECT_EQ(LcmText(std::string("a\0b\n\x7f" "c", 6)), "a?b??c");
  EXPECT_EQ(LcmText("plain text, 0.5 mm"), "plain text, 0.5 mm");
  EXPECT_EQ(LcmText("abcdef", 3), "abc");
  EXPECT_EQ(LcmText("", 3), "");
}

}  // namespace
}  // namespace pbvs
