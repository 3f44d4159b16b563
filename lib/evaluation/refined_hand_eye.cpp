#include "evaluation/refined_hand_eye.h"

#include <iomanip>
#include <sstream>

#include "geometry/roll_pitch_yaw.h"
#include "lcm_bridge/bus_names.h"

namespace pbvs {
namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

std::string Triple(const Vector3& v, double unit, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << "[" << unit * v.x() << ", " << unit * v.y()
      << ", " << unit * v.z() << "]";
  return out.str();
}

}  // namespace

std::optional<RefinedHandEye> LatestRefinedHandEye(const BusLog& log, std::string* why_not) {
  RefinedHandEye refined;
  refined.total_messages = static_cast<int>(log.target_model.size());
  const ModelEstimate* last_refined = nullptr;
  const ModelEstimate* last_any = nullptr;
  for (const ModelEstimate& model : log.target_model) {
    last_any = &model;
    if (model.hand_eye_state == HandEyeState::kRefined) {
      last_refined = &model;
      ++refined.refined_messages;
    }
  }
  if (last_refined != nullptr) {
    refined.model = *last_refined;
    return refined;
  }
  if (why_not != nullptr) {
    std::ostringstream msg;
    if (last_any == nullptr) {
      msg << "the log holds no valid TARGET_MODEL (expected the estimator's, with "
             "hand_eye_state REFINED)";
    } else {
      msg << "none of the log's " << refined.total_messages
          << " TARGET_MODEL messages has hand_eye_state REFINED (the last: "
          << ToString(last_any->hand_eye_state) << ", "
          << (last_any->hand_eye_message.empty() ? "no refinement ran (estimator_node.yaml "
                                                   "hand_eye.enabled?)"
                                                 : last_any->hand_eye_message)
          << ")";
    }
    *why_not = msg.str();
  }
  return std::nullopt;
}

std::string DescribeRefinedHandEye(const RefinedHandEye& refined) {
  const ModelEstimate& m = refined.model;
  std::ostringstream out;
  out << "X_EC refined from the target: p_EC = " << Triple(m.X_EC.translation(), 1.0, 5)
      << " m, rpy = " << Triple(RpyFromRotation(m.X_EC.linear()), kDeg, 4)
      << " deg, std " << Triple(m.std_p_EC, 1e3, 3) << " mm / " << Triple(m.std_theta_EC, kDeg, 4)
      << " deg (TARGET_MODEL at utime " << m.utime << "; " << refined.refined_messages << " of "
      << refined.total_messages << " TARGET_MODELs refined)";
  return out.str();
}

}  // namespace pbvs
