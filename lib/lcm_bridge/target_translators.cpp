#include "lcm_bridge/target_translators.h"

#include <algorithm>
#include <string>
#include <vector>

#include "lcm_bridge/field_checks.h"

namespace pbvs {
namespace {

// The field checks and pose conversions every translator shares (field_checks.h).
using namespace lcm_bridge_internal;  // NOLINT(build/namespaces)

static_assert(static_cast<int>(PoseEstimateStatus::kInitialising) ==
              target_pose_t::STATUS_INITIALISING);
static_assert(static_cast<int>(PoseEstimateStatus::kTracking) == target_pose_t::STATUS_TRACKING);
static_assert(static_cast<int>(PoseEstimateStatus::kLost) == target_pose_t::STATUS_LOST);
static_assert(static_cast<int>(HandEyeState::kConfig) == target_model_t::HAND_EYE_CONFIG);
static_assert(static_cast<int>(HandEyeState::kRefining) == target_model_t::HAND_EYE_REFINING);
static_assert(static_cast<int>(HandEyeState::kRefined) == target_model_t::HAND_EYE_REFINED);

void CheckPose(const target_pose_t& message) {
  CheckNonNegative("target_pose_t.utime", message.utime);
  CheckNonNegative("target_pose_t.publish_utime", message.publish_utime);
  CheckEnumValue("target_pose_t.status", message.status,
                 {"STATUS_INITIALISING", "STATUS_TRACKING", "STATUS_LOST"});
  CheckNonNegative("target_pose_t.model_version", message.model_version);
  CheckFiniteArray("target_pose_t.p_EO", message.p_EO, 3);
  CheckFiniteArray("target_pose_t.rpy_EO", message.rpy_EO, 3);
  CheckFiniteArray("target_pose_t.velocity", message.velocity, 6);
  CheckFiniteArray("target_pose_t.std", message.std, 6, /* non_negative = */ true);
  CheckNonNegative("target_pose_t.num_features_used", message.num_features_used);
}

void CheckFrameLabel(const std::string& where, int32_t label,
                     const std::vector<int32_t>& labels) {
  if (std::find(labels.begin(), labels.end(), label) == labels.end()) {
    ThrowExpected(where, "one of the model's labels", std::to_string(label));
  }
}

void CheckModel(const target_model_t& message) {
  CheckNonNegative("target_model_t.utime", message.utime);
  CheckNonNegative("target_model_t.publish_utime", message.publish_utime);
  CheckNonNegative("target_model_t.num_features", message.num_features);
  CheckArraySize("target_model_t.labels", message.labels.size(), message.num_features,
                 "num_features");
  CheckArraySize("target_model_t.points_O", message.points_O.size(), message.num_features,
                 "num_features");
  CheckArraySize("target_model_t.std_O", message.std_O.size(), message.num_features,
                 "num_features");
  CheckUniqueLabels("target_model_t.labels", message.labels);
  CheckRowsOfThree("target_model_t.points_O", message.points_O);
  CheckRowsOfThree("target_model_t.std_O", message.std_O, /* non_negative = */ true);
  CheckNonNegative("target_model_t.update_count", message.update_count);
  CheckNonNegative("target_model_t.model_version", message.model_version);
  CheckFiniteArray("target_model_t.converged_std", &message.converged_std, 1,
                   /* non_negative = */ true);
  CheckNonNegative("target_model_t.skips_feature_missing", message.skips_feature_missing);
  CheckNonNegative("target_model_t.skips_low_parallax", message.skips_low_parallax);
  CheckNonNegative("target_model_t.skips_degenerate", message.skips_degenerate);
  CheckFiniteArray("target_model_t.innovation_fit_px", &message.innovation_fit_px, 1,
                   /* non_negative = */ true);
  CheckFiniteArray("target_model_t.p_EC", message.p_EC, 3);
  CheckFiniteArray("target_model_t.rpy_EC", message.rpy_EC, 3);
  CheckFiniteArray("target_model_t.std_p_EC", message.std_p_EC, 3, /* non_negative = */ true);
  CheckFiniteArray("target_model_t.std_theta_EC", message.std_theta_EC, 3,
                   /* non_negative = */ true);
  CheckEnumValue("target_model_t.hand_eye_state", message.hand_eye_state,
                 {"HAND_EYE_CONFIG", "HAND_EYE_REFINING", "HAND_EYE_REFINED"});
  // An empty model (before initialisation) has no frame yet; a non-empty one is expressed in
  // the frame these three features define, so they must be distinct members of it.
  if (message.num_features > 0) {
    CheckFrameLabel("target_model_t.origin_label", message.origin_label, message.labels);
    CheckFrameLabel("target_model_t.axis_label", message.axis_label, message.labels);
    CheckFrameLabel("target_model_t.plane_label", message.plane_label, message.labels);
    if (message.origin_label == message.axis_label ||
        message.origin_label == message.plane_label ||
        message.axis_label == message.plane_label) {
      ThrowExpected("target_model_t.origin_label/axis_label/plane_label",
                    "three different labels",
                    std::to_string(message.origin_label) + "/" +
                        std::to_string(message.axis_label) + "/" +
                        std::to_string(message.plane_label));
    }
  }
}

Eigen::Matrix3Xd MatrixFromRows(const std::vector<std::vector<double>>& rows) {
  Eigen::Matrix3Xd matrix(3, static_cast<Eigen::Index>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    matrix.col(static_cast<Eigen::Index>(i)) = Vector3(rows[i][0], rows[i][1], rows[i][2]);
  }
  return matrix;
}

std::vector<std::vector<double>> RowsFromMatrix(const Eigen::Matrix3Xd& matrix) {
  std::vector<std::vector<double>> rows(static_cast<std::size_t>(matrix.cols()));
  for (Eigen::Index i = 0; i < matrix.cols(); ++i) {
    rows[static_cast<std::size_t>(i)] = {matrix(0, i), matrix(1, i), matrix(2, i)};
  }
  return rows;
}

}  // namespace

PoseEstimate FromLcm(const target_pose_t& message) {
  CheckPose(message);
  PoseEstimate estimate;
  estimate.utime = message.utime;
  estimate.publish_utime = message.publish_utime;
  estimate.status = static_cast<PoseEstimateStatus>(message.status);
  estimate.model_version = message.model_version;
  estimate.X_EO =
      PoseFromFields("target_pose_t.p_EO", message.p_EO, "target_pose_t.rpy_EO", message.rpy_EO);
  estimate.velocity = Eigen::Map<const PoseVector>(message.velocity);
  estimate.std = Eigen::Map<const PoseVector>(message.std);
  estimate.num_features_used = message.num_features_used;
  return estimate;
}

target_pose_t ToLcm(const PoseEstimate& estimate) {
  target_pose_t message{};  // value-initialised: auth (set by the signer) starts zero
  message.utime = estimate.utime;
  message.publish_utime = estimate.publish_utime;
  message.status = static_cast<int8_t>(estimate.status);
  message.model_version = estimate.model_version;
  PoseToFields("PoseEstimate.X_EO", estimate.X_EO, message.p_EO, message.rpy_EO);
  Eigen::Map<PoseVector>(message.velocity) = estimate.velocity;
  Eigen::Map<PoseVector>(message.std) = estimate.std;
  message.num_features_used = estimate.num_features_used;
  CheckPose(message);
  return message;
}

ModelEstimate FromLcm(const target_model_t& message) {
  CheckModel(message);
  ModelEstimate estimate;
  estimate.utime = message.utime;
  estimate.publish_utime = message.publish_utime;
  estimate.labels.assign(message.labels.begin(), message.labels.end());
  estimate.points_O = MatrixFromRows(message.points_O);
  estimate.std_O = MatrixFromRows(message.std_O);
  estimate.update_count = message.update_count;
  estimate.model_version = message.model_version;
  estimate.converged = message.converged;
  estimate.converged_std = message.converged_std;
  estimate.skips_feature_missing = message.skips_feature_missing;
  estimate.skips_low_parallax = message.skips_low_parallax;
  estimate.skips_degenerate = message.skips_degenerate;
  estimate.last_skip_reason = LcmText(message.last_skip_reason);
  estimate.origin_label = message.origin_label;
  estimate.axis_label = message.axis_label;
  estimate.plane_label = message.plane_label;
  estimate.consistency_warning = LcmText(message.consistency_warning);
  estimate.innovation_fit_px = message.innovation_fit_px;
  estimate.X_EC = PoseFromFields("target_model_t.p_EC", message.p_EC, "target_model_t.rpy_EC",
                                 message.rpy_EC);
  estimate.std_p_EC = Eigen::Map<const Vector3>(message.std_p_EC);
  estimate.std_theta_EC = Eigen::Map<const Vector3>(message.std_theta_EC);
  estimate.hand_eye_state = static_cast<HandEyeState>(message.hand_eye_state);
  estimate.hand_eye_message = LcmText(message.hand_eye_message);
  return estimate;
}

target_model_t ToLcm(const ModelEstimate& estimate) {
  const auto num_features = static_cast<int64_t>(estimate.labels.size());
  if (estimate.points_O.cols() != num_features || estimate.std_O.cols() != num_features) {
    ThrowExpected("ModelEstimate.points_O/std_O",
                  std::to_string(num_features) + " columns each (one per label)",
                  std::to_string(estimate.points_O.cols()) + "/" +
                      std::to_string(estimate.std_O.cols()));
  }
  target_model_t message{};  // value-initialised: auth (set by the signer) starts zero
  message.utime = estimate.utime;
  message.publish_utime = estimate.publish_utime;
  message.num_features = static_cast<int32_t>(num_features);
  message.labels.assign(estimate.labels.begin(), estimate.labels.end());
  message.points_O = RowsFromMatrix(estimate.points_O);
  message.std_O = RowsFromMatrix(estimate.std_O);
  message.update_count = estimate.update_count;
  message.model_version = estimate.model_version;
  message.converged = estimate.converged;
  message.converged_std = estimate.converged_std;
  message.skips_feature_missing = estimate.skips_feature_missing;
  message.skips_low_parallax = estimate.skips_low_parallax;
  message.skips_degenerate = estimate.skips_degenerate;
  message.last_skip_reason = LcmText(estimate.last_skip_reason);
  message.origin_label = estimate.origin_label;
  message.axis_label = estimate.axis_label;
  message.plane_label = estimate.plane_label;
  message.consistency_warning = LcmText(estimate.consistency_warning);
  message.innovation_fit_px = estimate.innovation_fit_px;
  PoseToFields("ModelEstimate.X_EC", estimate.X_EC, message.p_EC, message.rpy_EC);
  Eigen::Map<Vector3>(message.std_p_EC) = estimate.std_p_EC;
  Eigen::Map<Vector3>(message.std_theta_EC) = estimate.std_theta_EC;
  message.hand_eye_state = static_cast<int8_t>(estimate.hand_eye_state);
  message.hand_eye_message = LcmText(estimate.hand_eye_message);
  CheckModel(message);
  return message;
}

}  // namespace pbvs
