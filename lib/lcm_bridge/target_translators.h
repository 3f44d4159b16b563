#pragma once
// TARGET_POSE (target_pose_t) <-> PoseEstimate and TARGET_MODEL (target_model_t) <->
// ModelEstimate. Throws std::invalid_argument("...: expected X, received Y") on malformed
// input; ToLcm refuses to publish what FromLcm would reject.

#include "lcm_bridge/bus_types.h"
#include "pbvs/target_model_t.hpp"
#include "pbvs/target_pose_t.hpp"

namespace pbvs {

// Checks: status a STATUS_* constant; p_EO, rpy_EO, velocity finite; std finite and >= 0;
// model_version, num_features_used, utime, publish_utime >= 0. X_EO is built with
// R_EO = Rz(phi) Ry(theta) Rx(psi); ToLcm writes theta in [-pi/2, pi/2] (PoseVectorFromPose)
// and requires X_EO's rotation to be orthonormal.
PoseEstimate FromLcm(const target_pose_t& message);
target_pose_t ToLcm(const PoseEstimate& estimate);

// Checks: num_features >= 0 and equal to every array's size; labels unique; points_O finite;
// std_O finite and >= 0; counters and times >= 0; if there are features, origin_label,
// axis_label and plane_label are three different labels of the model.
ModelEstimate FromLcm(const target_model_t& message);
target_model_t ToLcm(const ModelEstimate& estimate);

}  // namespace pbvs
