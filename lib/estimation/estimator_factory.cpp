#include "estimation/estimator_factory.h"

#include <stdexcept>

namespace pbvs {
namespace {

constexpr EstimatorMethod kMethods[] = {EstimatorMethod::kDecoupled};

}  // namespace

const char* ToString(EstimatorMethod method) {
  switch (method) {
    case EstimatorMethod::kDecoupled:
      return "dekf";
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
                                               const DecoupledEstimatorOptions& options,
                                               const Eigen::Matrix3Xd& /*true_points_O*/) {
  switch (method) {
    case EstimatorMethod::kDecoupled:
      return std::make_unique<DecoupledEstimator>(camera, layout, X_EC, options);
  }
  throw std::invalid_argument("estimator method: unknown value");
}

}  // namespace pbvs
