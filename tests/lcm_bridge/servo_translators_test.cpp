#include "lcm_bridge/servo_translators.h"

#include <limits>

#include <gtest/gtest.h>

#include "lcm_bridge/bus_names.h"
#include "lcm_bridge/lcm_test_helpers.h"

namespace pbvs {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

ServoStatus MakeServoStatus() {
  ServoStatus status;
  status.utime = 8'000'000;
  status.publish_utime = 8'001'000;
  status.mode = ServoMode::kServo;
  status.error_translation = Vector3(0.01, -0.02, 0.03);
  status.error_theta_u = Vector3(0.0, 0.05, -0.1);
  status.error_translation_norm = status.error_translation.norm();
  status.error_rotation_norm = status.error_theta_u.norm();
  PoseVector W;
  W << 0.0, 0.0, 0.4, 0.0, 0.0, 3.0;
  status.X_EO_desired = PoseFromVector(W);
  status.released_theta_u = Vector3(0.01, -0.004, 0.0);
  status.reason = ServoReason::kOutOfView;
  status.message = "servoing: 5 features";
  return status;
}

TEST(ServoTranslatorsTest, RoundTripThroughBytes) {
  const ServoStatus sent = MakeServoStatus();
  const ServoStatus received = FromLcm(test::EncodeDecode(ToLcm(sent)));
  EXPECT_EQ(received.utime, sent.utime);
  EXPECT_EQ(received.publish_utime, sent.publish_utime);
  EXPECT_EQ(received.mode, sent.mode);
  EXPECT_TRUE(received.error_translation == sent.error_translation);
  EXPECT_TRUE(received.error_theta_u == sent.error_theta_u);
  EXPECT_TRUE(received.released_theta_u == sent.released_theta_u);
  EXPECT_EQ(received.error_translation_norm, sent.error_translation_norm);
  EXPECT_EQ(received.error_rotation_norm, sent.error_rotation_norm);
  EXPECT_TRUE(received.X_EO_desired.translation() == sent.X_EO_desired.translation());
  // The desired pose travels as rpy: exact to rounding only.
  EXPECT_TRUE(received.X_EO_desired.linear().isApprox(sent.X_EO_desired.linear(), 1e-14));
  EXPECT_EQ(received.reason, sent.reason);
  EXPECT_EQ(received.message, sent.message);
}

TEST(ServoTranslatorsTest, EveryReasonRoundTripsAndAnUnknownOneIsRejected) {
  for (int code = 0; code <= static_cast<int>(ServoReason::kCommand); ++code) {
    ServoStatus status = MakeServoStatus();
    status.reason = static_cast<ServoReason>(code);
    EXPECT_EQ(FromLcm(test::EncodeDecode(ToLcm(status))).reason, status.reason);
    EXPECT_STRNE(ToString(status.reason), "UNKNOWN");
  }
  servo_status_t message = ToLcm(MakeServoStatus());
  message.reason = 9;
  EXPECT_REJECTED(FromLcm(message), "servo_status_t.reason");
}

TEST(ServoTranslatorsTest, EveryModeRoundTrips) {
  for (ServoMode mode : {ServoMode::kWait, ServoMode::kExcite, ServoMode::kServo,
                         ServoMode::kConverged, ServoMode::kHold}) {
    ServoStatus status = MakeServoStatus();
    status.mode = mode;
    EXPECT_EQ(FromLcm(test::EncodeDecode(ToLcm(status))).mode, mode);
  }
  EXPECT_EQ(ToLcm(MakeServoStatus()).mode, servo_status_t::MODE_SERVO);
}

TEST(ServoTranslatorsTest, FromLcmRejectsBadInput) {
  const servo_status_t good = ToLcm(MakeServoStatus());
  servo_status_t message = good;
  message.error_translation[1] = kNaN;
  EXPECT_REJECTED(FromLcm(message), "servo_status_t.error_translation[1]: expected a finite");
  message = good;
  message.error_theta_u[2] = kInf;
  EXPECT_REJECTED(FromLcm(message), "servo_status_t.error_theta_u[2]");
  message = good;
  message.error_translation_norm = -0.1;
  EXPECT_REJECTED(FromLcm(message), "servo_status_t.error_translation_norm");
  message = good;
  message.error_rotation_norm = kNaN;
  EXPECT_REJECTED(FromLcm(message), "servo_status_t.error_rotation_norm");
  message = good;
  message.desired_p_EO[0] = kNaN;
  EXPECT_REJECTED(FromLcm(message), "servo_status_t.desired_p_EO[0]");
  message = good;
  message.desired_rpy_EO[1] = -kInf;
  EXPECT_REJECTED(FromLcm(message), "servo_status_t.desired_rpy_EO[1]");
  message = good;
  message.released_theta_u[2] = kNaN;
  EXPECT_REJECTED(FromLcm(message), "servo_status_t.released_theta_u[2]");
  message = good;
  message.mode = 5;
  EXPECT_REJECTED(FromLcm(message), "servo_status_t.mode: expected one of MODE_WAIT (0)");
}

TEST(ServoTranslatorsTest, ToLcmRefusesNaNAndNonRotations) {
  ServoStatus status = MakeServoStatus();
  status.error_theta_u.x() = kNaN;
  EXPECT_REJECTED(ToLcm(status), "servo_status_t.error_theta_u[0]");
  status = MakeServoStatus();
  status.X_EO_desired.linear() = Matrix3::Zero();
  EXPECT_REJECTED(ToLcm(status), "ServoStatus.X_EO_desired: expected a rotation matrix");
}

}  // namespace
}  // namespace pbvs
