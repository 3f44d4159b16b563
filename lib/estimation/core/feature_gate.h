#pragma once
// The per-feature chi-square gate of the image updates (pose EKF, augmented-state EKF): a
// feature is rejected when its normalised innovation nu_k^T S_k^-1 nu_k (2 dof) exceeds
// gate_chi2, with S_k = H_k P H_k^T + r I (+ an allowance of the caller's) its own 2 x 2
// block of the innovation covariance. A gate that would reject most features says the
// prediction is off (a model that just changed, a pose that drifted), not the measurements:
// then it rejects none and says it was overridden. So does one that would keep fewer than
// four of four or more (three points leave the pose ambiguous, feature_gate.cpp).

#include <Eigen/Core>
#include <vector>

namespace pbvs {

struct FeatureGate {
  std::vector<int> kept;   // model indices that pass, in the order of `used`
  std::vector<int> gated;  // those rejected (empty when overridden)
  bool overridden = false;
};

// `used`: the model indices of the m features in the update; `predicted` (2m) and `H`
// (2m x n) their stacked predictions and Jacobian at the state with covariance P (n x n);
// r the pixel variance; `allowances` empty or one 2 x 2 term per feature added to its S_k.
FeatureGate GateFeatures(const Eigen::Matrix2Xd& uv_px, const std::vector<int>& used,
                         const Eigen::VectorXd& predicted, const Eigen::MatrixXd& H,
                         const Eigen::Ref<const Eigen::MatrixXd>& P, double r, double gate_chi2,
                         const std::vector<Eigen::Matrix2d>& allowances = {});

}  // namespace pbvs
