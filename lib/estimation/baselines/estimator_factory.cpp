#include "estimation/baselines/estimator_factory.h"

#include <sstream>
#include <stdexcept>

#include "estimation/baselines/augmented_state_ekf.h"
#include "estimation/baselines/dual_ekf.h"
#include "estimation/baselines/ideal_model_estimator.h"
#include "estimation/decoupled_estimator.h"

namespace pbvs {
namespace {

constexpr EstimatorMethod kMethods[] = {EstimatorMethod::kDecoupled, EstimatorMethod::kAugmented,
                                        EstimatorMethod::kDual, EstimatorMethod::kIdealModel};

}  // namespace

const char* ToString(EstimatorMethod method) {
  switch (method) {
    case EstimatorMethod::kDecoupled:
      return "dekf";
    case EstimatorMethod::kAugmented:
      return "augmented";
    case EstimatorMethod::kDual:
      return "dual";
    case EstimatorMethod::kIdealModel:
      return "ideal_model";
  }
  return "unknown";
}

std::vector<std::string> EstimatorMethodNames() {
  std::vector<std::string> names;
  for (EstimatorMethod method : kMethods) names.emplace_back(ToString(method));
  return names;
}

EstimatorMethod ParseEstimatorMethod(const std::string& name) {
  for (EstimatorMethod method : kMethods) {
    if (name == ToString(method)) return method;
  }
  std::string known;
  for (const std::string& candidate : EstimatorMethodNames()) {
    known += (known.empty() ? "" : ", ") + candidate;
  }
  throw std::invalid_argument("estimator method: expected one of " + known + ", received \"" +
                              name + "\"");
}

std::unique_ptr<TargetEstimator> MakeEstimator(EstimatorMethod method,
                                               const PinholeCamera& camera,
                                               const TargetLayout& layout, const Pose& X_EC,
                                               const EstimatorOptions& options,
                                               const Eigen::Matrix3Xd& true_points_O) {
  switch (method) {
    case EstimatorMethod::kDecoupled:
      return std::make_unique<DecoupledEstimator>(camera, layout, X_EC, options);
    case EstimatorMethod::kAugmented:
      return std::make_unique<AugmentedStateEkf>(camera, layout, X_EC, options);
    case EstimatorMethod::kDual:
      return std::make_unique<DualEkf>(camera, layout, X_EC, options);
    case EstimatorMethod::kIdealModel:
      if (true_points_O.cols() != layout.num_points()) {
        std::ostringstream msg;
        msg << "estimator method ideal_model: expected the true model (3 x " << layout.num_points()
            << " points, simulation only), received "
            << (true_points_O.size() == 0 ? std::string("none")
                                          : "3 x " + std::to_string(true_points_O.cols()));
        throw std::invalid_argument(msg.str());
      }
      return std::make_unique<IdealModelEstimator>(camera, layout, X_EC, options, true_points_O);
  }
  throw std::invalid_argument("estimator method: unknown value");
}

}  // namespace pbvs
