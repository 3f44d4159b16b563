#include "estimation/core/feature_gate.h"

#include <algorithm>

#include <Eigen/Cholesky>

namespace pbvs {
namespace {

// Three points leave a perspective pose ambiguous (P3P has up to four solutions), so a gate
// that keeps three of five can hold the filter on a wrong pose those three fit while it
// rejects the two that disagree: the in-process closed-loop study met that, 34 deg off with
// the model right (docs/RESULTS.md). Four points in general position fix the pose.
constexpr size_t kFeaturesThatFixAPose = 4;

}  // namespace

FeatureGate GateFeatures(const Eigen::Matrix2Xd& uv_px, const std::vector<int>& used,
                         const Eigen::VectorXd& predicted, const Eigen::MatrixXd& H,
                         const Eigen::Ref<const Eigen::MatrixXd>& P, double r, double gate_chi2,
                         const std::vector<Eigen::Matrix2d>& allowances) {
  const Eigen::MatrixXd PHt = P * H.transpose();
  FeatureGate gate;
  for (int k = 0; k < static_cast<int>(used.size()); ++k) {
    Eigen::Matrix2d S_k =
        H.middleRows<2>(2 * k) * PHt.middleCols<2>(2 * k) + r * Eigen::Matrix2d::Identity();
    if (!allowances.empty()) S_k += allowances[static_cast<size_t>(k)];
    const Eigen::Vector2d nu = uv_px.col(used[k]) - predicted.segment<2>(2 * k);
    (nu.dot(S_k.ldlt().solve(nu)) > gate_chi2 ? gate.gated : gate.kept).push_back(used[k]);
  }
  const size_t must_keep =
      std::max((used.size() + 1) / 2, std::min(used.size(), kFeaturesThatFixAPose));
  if (gate.kept.size() < must_keep) {
    gate.overridden = true;
    gate.gated.clear();
    gate.kept = used;
  }
  return gate;
}

}  // namespace pbvs
