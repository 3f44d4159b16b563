#include "lcm_bridge/sim_translators.h"

#include <string>
#include <vector>

#include "lcm_bridge/field_checks.h"

namespace pbvs {
namespace {

// The field checks and pose conversions every translator shares (field_checks.h).
using namespace lcm_bridge_internal;  // NOLINT(build/namespaces)

void CheckRobotTruth(const sim_robot_truth_t& message) {
  CheckNonNegative("sim_robot_truth_t.utime", message.utime);
  CheckNonNegative("sim_robot_truth_t.num_joints", message.num_joints);
  CheckArraySize("sim_robot_truth_t.position", message.position.size(), message.num_joints,
                 "num_joints");
  CheckFiniteArray("sim_robot_truth_t.position", message.position.data(), message.num_joints);
}

void CheckTruth(const sim_truth_t& message) {
  CheckNonNegative("sim_truth_t.utime", message.utime);
  CheckNonNegative("sim_truth_t.image_seq", message.image_seq);
  CheckFiniteArray("sim_truth_t.p_EO", message.p_EO, 3);
  CheckFiniteArray("sim_truth_t.rpy_EO", message.rpy_EO, 3);
  CheckFiniteArray("sim_truth_t.p_BC", message.p_BC, 3);
  CheckFiniteArray("sim_truth_t.rpy_BC", message.rpy_BC, 3);
  CheckNonNegative("sim_truth_t.num_features", message.num_features);
  const int n = message.num_features;
  CheckArraySize("sim_truth_t.labels", message.labels.size(), n, "num_features");
  CheckArraySize("sim_truth_t.points_O", message.points_O.size(), n, "num_features");
  CheckArraySize("sim_truth_t.u", message.u.size(), n, "num_features");
  CheckArraySize("sim_truth_t.v", message.v.size(), n, "num_features");
  CheckArraySize("sim_truth_t.visible", message.visible.size(), n, "num_features");
  CheckUniqueLabels("sim_truth_t.labels", message.labels);
  CheckRowsOfThree("sim_truth_t.points_O", message.points_O);
  CheckFiniteArray("sim_truth_t.u", message.u.data(), n);
  CheckFiniteArray("sim_truth_t.v", message.v.data(), n);
}

}  // namespace

SimRobotTruth FromLcm(const sim_robot_truth_t& message) {
  CheckRobotTruth(message);
  SimRobotTruth truth;
  truth.utime = message.utime;
  truth.position = Eigen::Map<const Eigen::VectorXd>(message.position.data(), message.num_joints);
  return truth;
}

sim_robot_truth_t ToLcm(const SimRobotTruth& truth) {
  sim_robot_truth_t message{};  // value-initialised: auth (set by the signer) starts zero
  message.utime = truth.utime;
  message.num_joints = static_cast<int32_t>(truth.position.size());
  message.position.assign(truth.position.data(), truth.position.data() + truth.position.size());
  CheckRobotTruth(message);
  return message;
}

SimTruth FromLcm(const sim_truth_t& message) {
  CheckTruth(message);
  SimTruth truth;
  truth.utime = message.utime;
  truth.image_seq = message.image_seq;
  truth.X_EO = PoseFromFields("sim_truth_t.p_EO", message.p_EO, "sim_truth_t.rpy_EO",
                              message.rpy_EO);
  truth.X_BC = PoseFromFields("sim_truth_t.p_BC", message.p_BC, "sim_truth_t.rpy_BC",
                              message.rpy_BC);
  const int n = message.num_features;
  truth.labels.assign(message.labels.begin(), message.labels.end());
  truth.points_O.resize(3, n);
  truth.uv.resize(2, n);
  truth.visible.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    truth.points_O.col(i) =
        Vector3(message.points_O[i][0], message.points_O[i][1], message.points_O[i][2]);
    truth.uv.col(i) = Vector2(message.u[i], message.v[i]);
    truth.visible[i] = message.visible[i] != 0;
  }
  return truth;
}

sim_truth_t ToLcm(const SimTruth& truth) {
  const auto n = static_cast<int64_t>(truth.labels.size());
  if (truth.points_O.cols() != n || truth.uv.cols() != n ||
      static_cast<int64_t>(truth.visible.size()) != n) {
    ThrowExpected("SimTruth.points_O/uv/visible",
                  std::to_string(n) + " entries each (one per label)",
                  std::to_string(truth.points_O.cols()) + "/" + std::to_string(truth.uv.cols()) +
                      "/" + std::to_string(truth.visible.size()));
  }
  sim_truth_t message{};  // value-initialised: auth (set by the signer) starts zero
  message.utime = truth.utime;
  message.image_seq = truth.image_seq;
  PoseToFields("SimTruth.X_EO", truth.X_EO, message.p_EO, message.rpy_EO);
  PoseToFields("SimTruth.X_BC", truth.X_BC, message.p_BC, message.rpy_BC);
  message.num_features = static_cast<int32_t>(n);
  message.labels.assign(truth.labels.begin(), truth.labels.end());
  message.points_O.resize(static_cast<std::size_t>(n));
  message.u.resize(static_cast<std::size_t>(n));
  message.v.resize(static_cast<std::size_t>(n));
  message.visible.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    message.points_O[i] = {truth.points_O(0, i), truth.points_O(1, i), truth.points_O(2, i)};
    message.u[i] = truth.uv(0, i);
    message.v[i] = truth.uv(1, i);
    message.visible[i] = truth.visible[i] ? 1 : 0;
  }
  CheckTruth(message);
  return message;
}

}  // namespace pbvs
