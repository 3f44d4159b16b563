#pragma once
// The image update both image filters share (section IV): the features the state can
// predict, each gated on its own innovation (feature_gate.h) and predicted again without the
// rejected ones, then the Kalman update (kalman_update.h) and the three angles wrapped. The
// pose EKF runs it on its fixed 12-state, the augmented-state filter on pose and model.

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "estimation/core/feature_gate.h"
#include "estimation/core/kalman_update.h"
#include "estimation/core/pose_ekf.h"
#include "estimation/core/pose_state.h"
#include "geometry/roll_pitch_yaw.h"

namespace pbvs {

struct ImageUpdateOptions {
  double pixel_std = 0.5;  // px: R = pixel_std^2 I
  int min_features = 3;    // fewer usable: no update
  double gate_chi2 = 0.0;  // 0: no gate
};

// uv_px (2 x p) the measured features, `used` the model indices the state can predict
// (model_projection.h's UsableFeatures). predict(used, &predicted, &H) stacks the prediction
// (2m) and its Jacobian (2m x state size) at the state for those features; allowances(used)
// gives nothing or one 2 x 2 widening of each feature's gate (the model's own uncertainty).
// x and P, the state (its first 12 entries the pose state, pose_state.h) and covariance, are
// updated in place.
template <typename StateVector, typename StateCovariance, typename Predict, typename Allowances>
PoseUpdateResult GatedImageUpdate(const Eigen::Matrix2Xd& uv_px, std::vector<int> used,
                                  const ImageUpdateOptions& options, Predict&& predict,
                                  Allowances&& allowances, StateVector* x, StateCovariance* P) {
  PoseUpdateResult result;
  const double r = options.pixel_std * options.pixel_std;
  Eigen::VectorXd predicted;
  Eigen::MatrixXd H;
  for (int pass = 0; pass < 2; ++pass) {
    if (static_cast<int>(used.size()) < options.min_features) {
      result.num_gated = static_cast<int>(result.gated.size());
      return result;
    }
    predict(used, &predicted, &H);
    if (pass == 1 || options.gate_chi2 <= 0.0) break;
    const FeatureGate gate =
        GateFeatures(uv_px, used, predicted, H, *P, r, options.gate_chi2, allowances(used));
    result.gate_overridden = gate.overridden;
    result.gated = gate.gated;
    if (gate.gated.empty()) break;
    used = gate.kept;
  }
  result.num_gated = static_cast<int>(result.gated.size());
  const int m = static_cast<int>(used.size());
  Eigen::VectorXd z(2 * m);
  for (int k = 0; k < m; ++k) z.segment<2>(2 * k) = uv_px.col(used[k]);
  const Eigen::VectorXd innovation = z - predicted;
  KalmanUpdate(H, innovation, r, x, P);
  for (const int i : {kPhi, kTheta, kPsi}) (*x)[i] = WrapAngle((*x)[i]);
  result.updated = true;
  result.num_used = m;
  result.innovation_rms_px = std::sqrt(innovation.squaredNorm() / (2 * m));
  return result;
}

}  // namespace pbvs
