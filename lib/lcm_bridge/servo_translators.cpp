#include "lcm_bridge/servo_translators.h"

#include "lcm_bridge/field_checks.h"

namespace pbvs {
namespace {

// The field checks and pose conversions every translator shares (field_checks.h).
using namespace lcm_bridge_internal;  // NOLINT(build/namespaces)

static_assert(static_cast<int>(ServoMode::kWait) == servo_status_t::MODE_WAIT);
static_assert(static_cast<int>(ServoMode::kExcite) == servo_status_t::MODE_EXCITE);
static_assert(static_cast<int>(ServoMode::kServo) == servo_status_t::MODE_SERVO);
static_assert(static_cast<int>(ServoMode::kConverged) == servo_status_t::MODE_CONVERGED);
static_assert(static_cast<int>(ServoMode::kHold) == servo_status_t::MODE_HOLD);
static_assert(static_cast<int>(ServoReason::kNone) == servo_status_t::REASON_NONE);
static_assert(static_cast<int>(ServoReason::kRobotStatus) == servo_status_t::REASON_ROBOT_STATUS);
static_assert(static_cast<int>(ServoReason::kPose) == servo_status_t::REASON_POSE);
static_assert(static_cast<int>(ServoReason::kNotTracking) == servo_status_t::REASON_NOT_TRACKING);
static_assert(static_cast<int>(ServoReason::kModel) == servo_status_t::REASON_MODEL);
static_assert(static_cast<int>(ServoReason::kOutOfView) == servo_status_t::REASON_OUT_OF_VIEW);
static_assert(static_cast<int>(ServoReason::kGoalUnreachable) ==
              servo_status_t::REASON_GOAL_UNREACHABLE);
static_assert(static_cast<int>(ServoReason::kExcitation) == servo_status_t::REASON_EXCITATION);
static_assert(static_cast<int>(ServoReason::kCommand) == servo_status_t::REASON_COMMAND);

void CheckServoStatus(const servo_status_t& message) {
  CheckNonNegative("servo_status_t.utime", message.utime);
  CheckNonNegative("servo_status_t.publish_utime", message.publish_utime);
  CheckEnumValue("servo_status_t.mode", message.mode,
                 {"MODE_WAIT", "MODE_EXCITE", "MODE_SERVO", "MODE_CONVERGED", "MODE_HOLD"});
  CheckEnumValue("servo_status_t.reason", message.reason,
                 {"REASON_NONE", "REASON_ROBOT_STATUS", "REASON_POSE", "REASON_NOT_TRACKING",
                  "REASON_MODEL", "REASON_OUT_OF_VIEW", "REASON_GOAL_UNREACHABLE",
                  "REASON_EXCITATION", "REASON_COMMAND"});
  CheckFiniteArray("servo_status_t.error_translation", message.error_translation, 3);
  CheckFiniteArray("servo_status_t.error_theta_u", message.error_theta_u, 3);
  CheckFiniteArray("servo_status_t.error_translation_norm", &message.error_translation_norm, 1,
                   /* non_negative = */ true);
  CheckFiniteArray("servo_status_t.error_rotation_norm", &message.error_rotation_norm, 1,
                   /* non_negative = */ true);
  CheckFiniteArray("servo_status_t.desired_p_EO", message.desired_p_EO, 3);
  CheckFiniteArray("servo_status_t.desired_rpy_EO", message.desired_rpy_EO, 3);
  CheckFiniteArray("servo_status_t.released_theta_u", message.released_theta_u, 3);
}

}  // namespace

ServoStatus FromLcm(const servo_status_t& message) {
  CheckServoStatus(message);
  ServoStatus status;
  status.utime = message.utime;
  status.publish_utime = message.publish_utime;
  status.mode = static_cast<ServoMode>(message.mode);
  status.error_translation = Eigen::Map<const Vector3>(message.error_translation);
  status.error_theta_u = Eigen::Map<const Vector3>(message.error_theta_u);
  status.error_translation_norm = message.error_translation_norm;
  status.error_rotation_norm = message.error_rotation_norm;
  status.X_EO_desired = PoseFromFields("servo_status_t.desired_p_EO", message.desired_p_EO,
                                       "servo_status_t.desired_rpy_EO", message.desired_rpy_EO);
  status.released_theta_u = Eigen::Map<const Vector3>(message.released_theta_u);
  status.reason = static_cast<ServoReason>(message.reason);
  status.message = LcmText(message.message);
  return status;
}

servo_status_t ToLcm(const ServoStatus& status) {
  servo_status_t message{};  // value-initialised: auth (set by the signer) starts zero
  message.utime = status.utime;
  message.publish_utime = status.publish_utime;
  message.mode = static_cast<int8_t>(status.mode);
  Eigen::Map<Vector3>(message.error_translation) = status.error_translation;
  Eigen::Map<Vector3>(message.error_theta_u) = status.error_theta_u;
  message.error_translation_norm = status.error_translation_norm;
  message.error_rotation_norm = status.error_rotation_norm;
  PoseToFields("ServoStatus.X_EO_desired", status.X_EO_desired, message.desired_p_EO,
               message.desired_rpy_EO);
  Eigen::Map<Vector3>(message.released_theta_u) = status.released_theta_u;
  message.reason = static_cast<int8_t>(status.reason);
  message.message = LcmText(status.message);
  CheckServoStatus(message);
  return message;
}

}  // namespace pbvs
