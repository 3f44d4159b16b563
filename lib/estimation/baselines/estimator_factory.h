#pragma once
// Makes the online estimator a config names: the decoupled EKF or one of the baselines it is
// compared with, all behind the TargetEstimator interface and sharing one options struct
// (the baselines read the fields they have in common with the decoupled EKF).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "camera/pinhole_camera.h"
#include "estimation/estimator_options.h"
#include "estimation/target_estimator.h"
#include "target/target_layout.h"

namespace pbvs {

enum class EstimatorMethod {
  kDecoupled,   // "dekf": the paper's decoupled EKF (decoupled_estimator.h)
  kAugmented,   // "augmented": the augmented-state EKF (augmented_state_ekf.h)
  kDual,        // "dual": the dual EKF (dual_ekf.h)
  kIdealModel,  // "ideal_model": the pose EKF with the true model (ideal_model_estimator.h)
};

// "dekf", "augmented", "dual", "ideal_model": the names configs use.
const char* ToString(EstimatorMethod method);
std::vector<std::string> EstimatorMethodNames();
// Throws std::invalid_argument naming the known methods for anything else.
EstimatorMethod ParseEstimatorMethod(const std::string& name);

// `true_points_O` (3 x p) is the true model, needed only by kIdealModel (simulation only)
// and ignored by the others; kIdealModel throws std::invalid_argument if it is empty or not
// 3 x p.
std::unique_ptr<TargetEstimator> MakeEstimator(EstimatorMethod method,
                                               const PinholeCamera& camera,
                                               const TargetLayout& layout, const Pose& X_EC,
                                               const EstimatorOptions& options,
                                               const Eigen::Matrix3Xd& true_points_O = {});

}  // namespace pbvs
