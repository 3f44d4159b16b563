#include "estimation/pose_process_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pbvs {

void PoseProcessNoise::Validate() const {
  for (const double value : {linear_acceleration_psd, angular_acceleration_psd}) {
    if (!std::isfinite(value) || value < 0.0) {
      std::ostringstream msg;
      msg << "pose EKF process noise: expected a finite PSD >= 0, received " << value;
      throw std::invalid_argument(msg.str());
    }
  }
}

PoseCovariance PoseTransitionMatrix(double dt) {
  PoseCovariance A = PoseCovariance::Identity();
  for (int i = 0; i < 6; ++i) A(PositionIndexOf(i), RateIndexOf(i)) = dt;
  return A;
}

PoseCovariance PoseProcessCovariance(double dt, const PoseProcessNoise& noise) {
  PoseCovariance Q = PoseCovariance::Zero();
  for (int i = 0; i < 6; ++i) {
    const double q = i < 3 ? noise.linear_acceleration_psd : noise.angular_acceleration_psd;
    const int p = PositionIndexOf(i), v = RateIndexOf(i);
    Q(p, p) = q * dt * dt * dt / 3.0;
    Q(p, v) = Q(v, p) = q * dt * dt / 2.0;
    Q(v, v) = q * dt;
  }
  return Q;
}

}  // namespace pbvs
