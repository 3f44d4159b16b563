#pragma once
// The EKF measurement update of the baselines' dynamic-size states, for a measurement with
// isotropic noise r: K = P H^T (H P H^T + r I)^-1, x += K nu, and P in Joseph form,
// (I - K H) P (I - K H)^T + r K K^T, which keeps P symmetric positive definite despite
// rounding (section IV's K, x and P equations). The pose EKF keeps its own fixed-size copy:
// it runs on every frame of the closed loop.

#include <Eigen/Core>

namespace pbvs {

void KalmanUpdate(const Eigen::MatrixXd& H, const Eigen::VectorXd& innovation, double r,
                  Eigen::VectorXd* x, Eigen::MatrixXd* P);

}  // namespace pbvs
